#ifndef sphcast_tests_command_runner_h
#define sphcast_tests_command_runner_h

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

namespace sphcast
{
  namespace testing
  {
    /// Exit status and output of one `sphcast` invocation.
    struct CommandResult
    {
      int         exit_status = -1;
      std::string out;
      std::string err;
    };

    /// Run `sphcast ARGS` in @p work_dir; capture stdout and stderr.
    inline CommandResult
    run_sphcast(const std::string &args, const std::string &work_dir)
    {
      std::filesystem::create_directories(work_dir);
      const std::string out_file = work_dir + "/.stdout";
      const std::string err_file = work_dir + "/.stderr";
      // One OpenMP thread (see sph_gtest_main.cc); MPI may run as root.
      const char       *threads = std::getenv("SPHCAST_TEST_THREADS");
      const std::string env =
        std::string("OMP_NUM_THREADS=") + (threads ? threads : "1") +
        " OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 ";
      const std::string cmd = "cd '" + work_dir + "' && " + env +
                              "'" SPHCAST_EXECUTABLE "' " + args + " >'" +
                              out_file + "' 2>'" + err_file + "' </dev/null";
      const int     status = std::system(cmd.c_str());
      CommandResult r;
      r.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      auto slurp    = [](const std::string &f) {
        std::ifstream     in(f);
        std::stringstream s;
        s << in.rdbuf();
        return s.str();
      };
      r.out = slurp(out_file);
      r.err = slurp(err_file);
      std::filesystem::remove(out_file);
      std::filesystem::remove(err_file);
      return r;
    }

    /// A fresh, empty directory for one test: @p name under a folder named
    /// after the running test, so that tests ctest runs side by side never
    /// share (and remove) each other's files.
    inline std::string
    fresh_directory(const std::string &name)
    {
      std::string d = std::string(SPHCAST_TEST_OUTPUT_DIR);
      if (const auto *test =
            ::testing::UnitTest::GetInstance()->current_test_info())
        d += std::string("/") + test->test_suite_name() + "." + test->name();
      d += "/" + name;
      std::filesystem::remove_all(d);
      std::filesystem::create_directories(d);
      return d;
    }

    /// Write @p text to @p path.
    inline void
    write_text(const std::string &path, const std::string &text)
    {
      std::ofstream out(path);
      out << text;
    }
    /// The summary.json keys every command that runs a case writes (`run`
    /// and `mould`); each command's test adds its own.
    inline const std::vector<std::string> &
    common_summary_keys()
    {
      static const std::vector<std::string> keys{
        "case",
        "dim",
        "end_time_s",
        "steps",
        "wall_time_s",
        "particles",
        "mould_dofs",
        "particle_steps_per_second",
        "peak_memory_bytes",
        "energy_balance_relative_error",
        "mass_balance_relative_error",
        "errors"};
      return keys;
    }
  } // namespace testing
} // namespace sphcast

#endif
