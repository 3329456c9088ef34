#ifndef sphcast_apps_benchmarks_h
#define sphcast_apps_benchmarks_h

#include "command_line.h"

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace sphcast
{
  /**
   * Rows of one benchmark: named numeric columns (units in the names), and
   * optionally a first text column @p label_column (a check's or a
   * section's name) with one entry of @p labels per row.
   */
  struct BenchTable
  {
    std::vector<std::string>         columns;
    std::vector<std::vector<double>> rows;
    std::string                      label_column;
    std::vector<std::string>         labels;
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
    /// Run only when named (or with --quick): the whole benchmark takes
    /// longer than all the others together.
    bool on_request = false;
  };

  /// Every benchmark, in the order `sphcast bench` runs them.
  std::vector<Benchmark>
  benchmarks();

  /**
   * The profile of the time loop so far (SectionTimer): every section's
   * seconds and share of the total, the sections grouped into neighbour
   * search, SPH forces, SPH integration, heat, coupling, FEM solve, output
   * and other, and the coupling's share of the simulation step (SPH step +
   * coupling + FEM, output and health checks excluded). For summary.json
   * "profile" and the `profile` benchmark.
   */
  nlohmann::json
  run_profile_json();

  namespace bench
  {
    /// Restart the peak-memory watermark of this process (Linux
    /// /proc/self/clear_refs), so that each row reports its own peak.
    void
    reset_peak_memory();

    /// Peak resident memory since the last reset_peak_memory() [bytes].
    double
    peak_memory();

    /// Wall-clock seconds since construction.
    class Stopwatch
    {
    public:
      Stopwatch();
      double
      seconds() const;

    private:
      double start;
    };

    /// Path of this executable.
    std::string
    executable();

    /// Run `sphcast ARGS` (this executable) as a child process with the
    /// parent's MPI environment removed (a singleton MPI process must not
    /// leak its PMIx variables into a fresh mpirun); stdout and stderr go
    /// to @p log. @p prefix goes before the executable (e.g. "mpirun -np
    /// 2"). Returns the exit status.
    int
    run_self(const std::string &prefix,
             const std::string &args,
             const std::string &log);

    /// The first of @p candidates (relative to the working directory, then
    /// to the repository root above this executable) that exists; empty if
    /// none.
    std::string
    find_file(const std::vector<std::string> &candidates);

    /// The verification sweeps (Poiseuille, dam break, slab, Stefan,
    /// coupled half-spaces, FEM manufactured solution) and the hard-case
    /// stability suite (benchmarks_accuracy.cc).
    std::vector<Benchmark>
    accuracy_benchmarks();

    /// The profile of the coupled gravity case (benchmarks_profile.cc).
    Benchmark
    profile_benchmark();

    /// The dam break of Lobovsky et al. (2014) against its measured wall
    /// pressure peaks (benchmarks_validation.cc).
    Benchmark
    lobovsky_benchmark();

    /// The casting cases from pour to fully solid, wall time by phase
    /// (benchmarks_time_to_solution.cc).
    Benchmark
    time_to_solution_benchmark();
  } // namespace bench
} // namespace sphcast

#endif
