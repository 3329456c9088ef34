// The benchmarks of `sphcast bench`. Each returns a table; bench_command.cc
// writes it as CSV and JSON. Throughput and FEM scaling here, the
// verification sweeps and the stability suite in benchmarks_accuracy.cc, the
// profile in benchmarks_profile.cc.
#include "benchmarks.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mpi.h>
#include <sphcast/common/progress.h>
#include <sphcast/verification/mould_benchmark.h>
#include <sphcast/verification/sph_benchmark.h>
#include <sstream>
#include <sys/wait.h>
#include <vector>

extern char **environ;

namespace sphcast
{
  namespace bench
  {
    void
    reset_peak_memory()
    {
      // "5" resets the resident-set high-water mark (Linux >= 4.0).
      std::ofstream f("/proc/self/clear_refs");
      if (f)
        f << "5";
    }

    double
    peak_memory()
    {
      std::ifstream in("/proc/self/status");
      std::string   line;
      while (std::getline(in, line))
        if (line.rfind("VmHWM:", 0) == 0)
          return 1024. * std::stod(line.substr(6));
      return static_cast<double>(peak_memory_bytes());
    }

    Stopwatch::Stopwatch()
      : start(std::chrono::duration<double>(
                std::chrono::steady_clock::now().time_since_epoch())
                .count())
    {}

    double
    Stopwatch::seconds() const
    {
      return std::chrono::duration<double>(
               std::chrono::steady_clock::now().time_since_epoch())
               .count() -
             start;
    }

    std::string
    executable()
    {
      std::error_code ec;
      const auto      p = std::filesystem::read_symlink("/proc/self/exe", ec);
      return ec ? std::string("sphcast") : p.string();
    }

    int
    run_self(const std::string &prefix,
             const std::string &args,
             const std::string &log)
    {
      std::string unset;
      for (char **e = environ; *e; ++e)
        {
          const std::string v(*e);
          const std::string name = v.substr(0, v.find('='));
          const bool        mpi  = name.rfind("PMIX_", 0) == 0 ||
                           (name.rfind("OMPI_", 0) == 0 &&
                            name.rfind("OMPI_ALLOW_RUN_AS_ROOT", 0) != 0 &&
                            name != "OMPI_MCA_btl_vader_single_copy_mechanism");
          if (mpi)
            unset += " -u " + name;
        }
      const std::string cmd = "env" + unset +
                              " OMPI_ALLOW_RUN_AS_ROOT=1"
                              " OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " +
                              prefix + (prefix.empty() ? "" : " ") + "'" +
                              executable() + "' " + args + " > '" + log +
                              "' 2>&1";
      const int status = std::system(cmd.c_str());
      return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }

    std::string
    find_file(const std::vector<std::string> &candidates)
    {
      // build-*/apps/sphcast: the repository is two folders up.
      const auto root =
        std::filesystem::path(executable()).parent_path().parent_path() / "..";
      for (const auto &c : candidates)
        {
          if (std::filesystem::exists(c))
            return c;
          if (std::filesystem::exists(root / c))
            return (root / c).lexically_normal().string();
        }
      return {};
    }
  } // namespace bench

  namespace
  {
    /// SPH dam break: particle-steps/s, interactions/s and bytes per
    /// particle at three sizes, 2D and 3D, with 1 and 2 threads.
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
                   "bytes_per_particle",
                   "peak_memory_bytes"};
      const std::vector<std::size_t> sizes_2d =
        cl.quick ? std::vector<std::size_t>{10000, 40000} :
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
              bench::reset_peak_memory();
              const sph::SphBenchRow r =
                sph::benchmark_dam_break(dim, n, steps, nt);
              t.rows.push_back({static_cast<double>(r.dim),
                                static_cast<double>(r.n_particles),
                                static_cast<double>(r.threads),
                                r.particle_steps_per_second,
                                r.particle_steps_per_second / r.threads,
                                r.interactions_per_second,
                                r.bytes_per_particle,
                                bench::peak_memory()});
            }
      return t;
    }

    std::vector<std::string>
    mould_columns()
    {
      return {"dim",
              "ranks",
              "n_dofs",
              "seconds_per_step",
              "cg_iterations",
              "dof_steps_per_second",
              "peak_memory_bytes"};
    }

    /// Mould FEM on MPI_COMM_WORLD: time per step against DoFs.
    BenchTable
    mould_fem(const CommandLine &cl)
    {
      BenchTable t;
      t.columns = mould_columns();
      int ranks = 1;
      MPI_Comm_size(MPI_COMM_WORLD, &ranks);
      for (const int dim : {2, 3})
        {
          std::vector<unsigned> refinements = dim == 2 ?
                                                std::vector<unsigned>{4, 5, 6} :
                                                std::vector<unsigned>{2, 3, 4};
          if (cl.quick)
            refinements.resize(2);
          bench::reset_peak_memory();
          for (const auto &r : fem::benchmark_mould(dim, refinements))
            t.rows.push_back({static_cast<double>(r.dim),
                              static_cast<double>(ranks),
                              static_cast<double>(r.n_dofs),
                              r.seconds_per_step,
                              static_cast<double>(r.cg_iterations),
                              r.n_dofs / r.seconds_per_step,
                              bench::peak_memory()});
        }
      return t;
    }

    /// Mould FEM on 1 rank (this process) and 2 ranks (`mpirun -np 2
    /// sphcast bench mould_fem` as a child): the same meshes, so the rows
    /// pair up.
    BenchTable
    mould_fem_ranks(const CommandLine &cl)
    {
      BenchTable t   = mould_fem(cl);
      const auto dir = std::filesystem::path(cl.output_directory.empty() ?
                                               "results/bench" :
                                               cl.output_directory) /
                       "mould_fem_2_ranks";
      std::filesystem::create_directories(dir);
      const int     status = bench::run_self("mpirun -np 2 --oversubscribe",
                                         std::string("bench mould_fem") +
                                           (cl.quick ? " --quick" : "") +
                                           " --output '" + dir.string() + "'",
                                         (dir / "log.txt").string());
      std::ifstream in(dir / "mould_fem.csv");
      std::string   line;
      if (status != 0 || !std::getline(in, line))
        {
          // No MPI run: the 1-rank rows stand; the log says why.
          t.columns.push_back("mpirun_failed");
          for (auto &r : t.rows)
            r.push_back(1.);
          return t;
        }
      while (std::getline(in, line))
        {
          std::vector<double> row;
          std::stringstream   s(line);
          std::string         cell;
          while (std::getline(s, cell, ','))
            row.push_back(std::stod(cell));
          if (row.size() == t.columns.size())
            t.rows.push_back(row);
        }
      return t;
    }
  } // namespace

  std::vector<Benchmark>
  benchmarks()
  {
    std::vector<Benchmark> all = bench::accuracy_benchmarks();
    all.push_back({"sph_throughput",
                   "SPH dam break: particle-steps/s, interactions/s, "
                   "bytes/particle against particle count and threads (2D, "
                   "3D)",
                   sph_throughput});
    all.push_back({"mould_fem",
                   "mould conduction on the ranks of this process: seconds "
                   "per step and CG iterations against DoFs (2D, 3D)",
                   mould_fem});
    all.push_back({"mould_fem_ranks",
                   "mould conduction on 1 and 2 MPI ranks (mpirun -np 2 "
                   "sphcast bench mould_fem as a child)",
                   mould_fem_ranks});
    all.push_back(bench::profile_benchmark());
    all.push_back(bench::lobovsky_benchmark());
    all.push_back(bench::time_to_solution_benchmark());
    return all;
  }
} // namespace sphcast
