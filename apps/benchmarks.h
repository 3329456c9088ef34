#ifndef sphcast_apps_benchmarks_h
#define sphcast_apps_benchmarks_h

#include "command_line.h"

#include <functional>
#include <string>
#include <vector>

namespace sphcast
{
  /// Rows of one benchmark: named numeric columns (units in the names).
  struct BenchTable
  {
    std::vector<std::string>         columns;
    std::vector<std::vector<double>> rows;
  };

  /**
   * A named benchmark of `sphcast bench`: a sweep (resolution, particle
   * count, threads, coupling step) measuring error against a reference and
   * the time it took. `--quick` runs the smallest sizes only.
   */
  struct Benchmark
  {
    std::string                                    name;
    std::string                                    description;
    std::function<BenchTable(const CommandLine &)> run;
  };

  /// Every benchmark, in the order `sphcast bench` runs them.
  std::vector<Benchmark>
  benchmarks();
} // namespace sphcast

#endif
