#ifndef sphcast_apps_commands_h
#define sphcast_apps_commands_h

#include "command_line.h"

namespace sphcast
{
  /**
   * Run the sub-command of @p command_line and return the process exit
   * status: 0 success, 1 failure of the run (or of a verification), 2 bad
   * input (thrown as InputError, before anything is written).
   */
  int
  run_command(const CommandLine &command_line);

  /// `sphcast run CASE.prm`: a scene, with mould and coupling if it has one.
  int
  run_scene_command(const CommandLine &command_line);

  /// `sphcast verify [NAME...]`: the verification suite, verify.json.
  int
  run_verify_command(const CommandLine &command_line);

  /// `sphcast bench [NAME...]`: speed against error.
  int
  run_bench_command(const CommandLine &command_line);

  /// `sphcast params [run|mould]`: every parameter with its documentation.
  int
  run_params_command(const CommandLine &command_line);
} // namespace sphcast

#endif
