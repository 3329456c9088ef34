#ifndef sphcast_apps_prepare_command_h
#define sphcast_apps_prepare_command_h

#include "command_line.h"

namespace sphcast
{
  /**
   * `sphcast prepare PART.prm`: from a part surface, the gating and a mould
   * kind to a casting case (prepare::MouldBuilder, prepare::StarterCase).
   * Writes NAME.prm, NAME.msh, NAME_cavity.stl and prepare.json into
   * --output DIR, else prepared/NAME. Returns 0; throws InputError for bad
   * input or geometry, before anything is written.
   */
  int
  run_prepare_command(const CommandLine &command_line);
} // namespace sphcast

#endif
