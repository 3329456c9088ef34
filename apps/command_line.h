#ifndef sphcast_apps_command_line_h
#define sphcast_apps_command_line_h

#include <string>
#include <utility>
#include <vector>

namespace sphcast
{
  /**
   * The parsed command line of `sphcast SUBCOMMAND [ARGS] [OPTIONS]`.
   */
  struct CommandLine
  {
    /// run, mould, verify, bench or params.
    std::string command;
    /// Positional arguments after the sub-command (case file, case names).
    std::vector<std::string> arguments;
    /// `--set "Section/Name=value"` overrides, in the order given.
    std::vector<std::pair<std::string, std::string>> overrides;
    /// `--threads N`; 0 means the OpenMP default.
    unsigned int threads = 0;
    /// `--output DIR`; empty means the case's own `Output/Directory`.
    std::string output_directory;
    /// `--quick`: the short variant of verify/bench (for tests and CI).
    bool quick = false;
    /// `--restart DIR`: continue `sphcast run` from the checkpoint in DIR
    /// (a run's output directory or its checkpoint/ folder); empty: start
    /// from the beginning.
    std::string restart_directory;
  };

  /**
   * Parse argv. Throws InputError ("command line", option, message, allowed)
   * for an unknown option or a malformed value.
   */
  CommandLine
  parse_command_line(int argc, char **argv);
} // namespace sphcast

#endif
