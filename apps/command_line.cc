#include "command_line.h"

#include <cstdlib>
#include <sphcast/common/input_error.h>
#include <string>

namespace sphcast
{
  namespace
  {
    const char *const where = "command line";

    std::string
    value_of(int &i, const int argc, char **argv, const std::string &option)
    {
      if (i + 1 >= argc)
        throw InputError(where, option, "needs a value");
      return argv[++i];
    }
  } // namespace

  CommandLine
  parse_command_line(int argc, char **argv)
  {
    CommandLine cl;
    for (int i = 1; i < argc; ++i)
      {
        const std::string a = argv[i];
        if (a == "--help" || a == "-h")
          cl.command = "help";
        else if (a == "--version")
          cl.command = "version";
        else if (a == "--set")
          {
            const std::string s   = value_of(i, argc, argv, a);
            const auto        eq  = s.find('=');
            const auto        key = s.substr(0, eq);
            if (eq == std::string::npos || key.empty() || key.find('/') == 0 ||
                key.back() == '/')
              throw InputError(where,
                               "--set " + s,
                               "is not of the form Section/Name=value",
                               "\"Section/Subsection/Name=value\"");
            cl.overrides.emplace_back(key, s.substr(eq + 1));
          }
        else if (a == "--threads")
          {
            const std::string s = value_of(i, argc, argv, a);
            char             *end;
            const long        n = std::strtol(s.c_str(), &end, 10);
            if (*end != '\0' || n < 1 || n > 1024)
              throw InputError(where,
                               "--threads " + s,
                               "is not a thread count",
                               "an integer in [1, 1024]");
            cl.threads = static_cast<unsigned int>(n);
          }
        else if (a == "--output")
          cl.output_directory = value_of(i, argc, argv, a);
        else if (a == "--quick")
          cl.quick = true;
        else if (a == "--restart")
          cl.restart_directory = value_of(i, argc, argv, a);
        else if (a.size() > 1 && a[0] == '-')
          throw InputError(where,
                           a,
                           "unknown option",
                           "--set, --threads, --output, --quick, "
                           "--restart, --help, --version");
        else if (cl.command.empty())
          cl.command = a;
        else
          cl.arguments.push_back(a);
      }
    if (cl.command.empty())
      cl.command = "help";
    // Only a scene run writes checkpoints; elsewhere the option would be
    // silently ignored.
    if (!cl.restart_directory.empty() && cl.command != "run")
      throw InputError(where,
                       "--restart " + cl.restart_directory,
                       "only `sphcast run` continues from a checkpoint",
                       "sphcast run CASE.prm --restart DIR");
    return cl;
  }
} // namespace sphcast
