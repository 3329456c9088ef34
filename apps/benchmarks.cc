// The benchmarks of `sphcast bench`. Each returns a table; bench_command.cc
// writes it as CSV and JSON.
#include "benchmarks.h"

#include <algorithm>
#include <sphcast/fem/mould_benchmark.h>
#include <sphcast/sph/benchmark.h>
#include <vector>

namespace sphcast
{
  namespace
  {
    /// SPH dam break: particle-steps/s, interactions/s and bytes per
    /// particle at three sizes, 2D and 3D, with every thread count up to
    /// the machine's (1, 2 here).
    BenchTable
    sph_throughput(const CommandLine &cl)
    {
      BenchTable t;
      t.columns = {"dim",
                   "n_particles",
                   "threads",
                   "particle_steps_per_second",
                   "particle_steps_per_second_per_thread",
                   "interactions_per_second",
                   "bytes_per_particle"};
      const std::vector<std::size_t> sizes_2d =
        cl.quick ? std::vector<std::size_t>{10000} :
                   std::vector<std::size_t>{10000, 100000, 1000000};
      const std::vector<std::size_t> sizes_3d =
        cl.quick ? std::vector<std::size_t>{10000} :
                   std::vector<std::size_t>{10000, 100000, 1000000};
      std::vector<unsigned> threads{1, 2};
      if (cl.threads > 0)
        threads = {cl.threads};
      for (const int dim : {2, 3})
        for (const std::size_t n : dim == 2 ? sizes_2d : sizes_3d)
          for (const unsigned nt : threads)
            {
              // Fewer steps for the big scenes keep the sweep in minutes.
              const unsigned steps = n >= 1000000 ? 10 : n >= 100000 ? 30 : 100;
              const sph::SphBenchRow r =
                sph::benchmark_dam_break(dim, n, steps, nt);
              t.rows.push_back({static_cast<double>(r.dim),
                                static_cast<double>(r.n_particles),
                                static_cast<double>(r.threads),
                                r.particle_steps_per_second,
                                r.particle_steps_per_second / r.threads,
                                r.interactions_per_second,
                                r.bytes_per_particle});
            }
      return t;
    }

    /// Mould FEM: time per step against DoFs and AMG iterations.
    BenchTable
    mould_fem(const CommandLine &cl)
    {
      BenchTable t;
      t.columns = {"dim",
                   "n_dofs",
                   "seconds_per_step",
                   "cg_iterations",
                   "dofs_per_second"};
      for (const int dim : {2, 3})
        {
          std::vector<unsigned> refinements = dim == 2 ?
                                                std::vector<unsigned>{4, 5, 6} :
                                                std::vector<unsigned>{2, 3, 4};
          if (cl.quick)
            refinements.resize(2);
          for (const auto &r : fem::benchmark_mould(dim, refinements))
            t.rows.push_back({static_cast<double>(r.dim),
                              static_cast<double>(r.n_dofs),
                              r.seconds_per_step,
                              static_cast<double>(r.cg_iterations),
                              r.n_dofs / r.seconds_per_step});
        }
      return t;
    }
  } // namespace

  std::vector<Benchmark>
  benchmarks()
  {
    return {{"sph_throughput",
             "SPH dam break: particle-steps/s, interactions/s, bytes/particle "
             "against particle count and threads (2D, 3D)",
             sph_throughput},
            {"mould_fem",
             "mould conduction: seconds per step and CG iterations against "
             "DoFs (2D, 3D)",
             mould_fem}};
  }
} // namespace sphcast
