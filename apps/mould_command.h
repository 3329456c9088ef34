#ifndef sphcast_apps_mould_command_h
#define sphcast_apps_mould_command_h

#include "command_line.h"

namespace sphcast
{
  /**
   * `sphcast mould CASE.prm`: stand-alone thermal analysis of the mould (FEM
   * heat conduction with the cavity's melt-temperature history, or die
   * cycling). Writes parameters.prm, log.txt, probes.csv, ledger.csv,
   * cycles.csv (die cycling), mould_*.vtu/.pvtu with mould.pvd and
   * summary.json. Collective over MPI_COMM_WORLD; rank 0 writes everything
   * but the per-rank field pieces. Returns 0, or 1 when the run fails;
   * throws InputError for bad input before anything is written.
   */
  int
  run_mould_command(const CommandLine &command_line);
} // namespace sphcast

#endif
