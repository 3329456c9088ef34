// Checkpoint and restart of `sphcast run` (issue 7): the HDF5 state file
// round-trips bit for bit; a coupled casting killed after a checkpoint and
// restarted with --restart ends exactly where an uninterrupted run ends
// (particles, mould, series, summary); a restart of a different case is
// refused; a run stopped by its health check keeps its last good
// checkpoint. And the implicit coupling of a flowing scene (issue 6).
#include "checkpoint_file.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <command_runner.h>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

using namespace sphcast;
using namespace sphcast::testing;

namespace
{
  std::string
  slurp(const std::string &path)
  {
    std::ifstream     in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

  /// Every entry of @p a equals that of @p b bit for bit, but for those
  /// named in @p except.
  void
  expect_bitwise_equal(const StateArchive             &a,
                       const StateArchive             &b,
                       const std::vector<std::string> &except = {})
  {
    auto skipped = [&](const std::string &name) {
      return std::find(except.begin(), except.end(), name) != except.end();
    };
    EXPECT_EQ(a.n_entries(), b.n_entries());
    for (const auto &[name, v] : a.real_entries())
      {
        if (skipped(name))
          continue;
        ASSERT_TRUE(b.contains(name)) << name;
        const auto &w = b.reals(name);
        ASSERT_EQ(v.size(), w.size()) << name;
        EXPECT_EQ(std::memcmp(v.data(), w.data(), v.size() * sizeof(double)), 0)
          << name;
      }
    for (const auto &[name, v] : a.integer_entries())
      if (!skipped(name))
        EXPECT_EQ(v, b.integers(name)) << name;
    for (const auto &[name, v] : a.text_entries())
      if (!skipped(name))
        EXPECT_EQ(v, b.text(name)) << name;
  }

  /**
   * The tiny coupled casting of run_cases_tests.cc (a 4 mm A356 pool on an
   * H13 die, more poured through an inlet, heat, solidification), made to
   * freeze within its few hundredths of a second: melt at 620 °C (5 K
   * above the liquidus) on a die at 100 °C through an IHTC of 2e4, and
   * particles frozen at a solid fraction of 0.2. A checkpoint every
   * @p checkpoint_interval of simulated time.
   */
  std::string
  coupled_case(const double end_time, const double checkpoint_interval)
  {
    std::ostringstream t;
    t << "set Dimension = 2\nset Case name = tiny_coupled\n"
      << "subsection Time\n  set End time = " << end_time
      << "\n  set Time step = 0.001\nend\n"
      << "subsection Output\n  set Interval = 0.01\n"
      << "  set Probe interval = 0.002\n"
      << "  set Checkpoint interval = " << checkpoint_interval << "\nend\n"
      << "subsection Geometry\n  set Particle spacing = 0.001\n"
      << "  set Container boxes = 0.01,0.01 : 0.04,0.045\n"
      << "  set Open top = true\n"
      << "  set Fluid boxes = 0.01,0.01 : 0.04,0.014\n"
      << "  set Domain = 0.005,0.005 : 0.045,0.046\nend\n"
      << "subsection Inflow\n  set Inlets = 0.025,0.025 : 0,-1 : 0.005\n"
      << "  set Speed table = 0:0.3\nend\n"
      << "subsection Probes\n  set Fill region = 0.01,0.01 : 0.04,0.016\nend\n"
      << "subsection Heat\n  set Enabled = true\n"
      << "  set Initial melt temperature = 620\n"
      << "  subsection Thermal wall\n    set Type = Adiabatic\n  end\nend\n"
      << "subsection Solidification\n  set Enabled = true\n"
      << "  set Coherency fraction = 0.2\nend\n"
      << "subsection Coupling\n  set Sub-steps = 50\n"
      << "  set Interfacial heat transfer coefficient = 20000\nend\n"
      << "subsection Mould\n  set Enabled = true\n"
      << "  set Cavity boundaries = cavity\n"
      << "  set Initial temperature = 100\n"
      << "  set Probes = floor: 0.025, 0.0095\n"
      << "  subsection Mesh\n    set Source = block\n"
      << "    set Block size = 0.05, 0.03\n    set Block cells = 25, 15\n"
      << "    set Cavity = 0.01, 0.01, 0.04, 0.03\n  end\n"
      << "  subsection Materials\n    set Assignment = mould: h13_steel\n  end\n"
      << "  subsection Time integration\n    set Nonlinear tolerance = 1e-10\n"
      << "  end\n"
      << "  subsection Linear solver\n    set Tolerance = 1e-13\n  end\n"
      << "end\n";
    return t.str();
  }

  /**
   * Start `sphcast ARGS...` in @p work_dir (one thread) and SIGKILL it as
   * soon as @p watched exists. Returns whether it was killed (false: it
   * ended first).
   */
  bool
  run_and_kill_when(const std::vector<std::string> &args,
                    const std::string              &work_dir,
                    const std::string              &watched)
  {
    const pid_t pid = ::fork();
    if (pid == 0)
      {
        if (::chdir(work_dir.c_str()) != 0)
          ::_exit(127);
        ::setenv("OMP_NUM_THREADS", "1", 1);
        ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
        ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
        std::FILE *out = std::freopen(".killed_stdout", "w", stdout);
        std::FILE *err = std::freopen(".killed_stderr", "w", stderr);
        (void)out;
        (void)err;
        std::vector<char *> argv{const_cast<char *>(SPHCAST_EXECUTABLE)};
        for (const auto &a : args)
          argv.push_back(const_cast<char *>(a.c_str()));
        argv.push_back(nullptr);
        ::execv(SPHCAST_EXECUTABLE, argv.data());
        ::_exit(127);
      }
    int status = 0;
    for (;;)
      {
        if (std::filesystem::exists(watched))
          {
            ::kill(pid, SIGKILL);
            ::waitpid(pid, &status, 0);
            return WIFSIGNALED(status);
          }
        if (::waitpid(pid, &status, WNOHANG) == pid)
          return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
  }

  /// A ParaView file without the line in which deal.II dates it.
  std::string
  undated(const std::string &path)
  {
    std::istringstream in(slurp(path));
    std::string        line, out;
    while (std::getline(in, line))
      if (line.find("generated by the deal.II library on") == std::string::npos)
        out += line + '\n';
    return out;
  }

  nlohmann::json
  read_summary(const std::string &dir)
  {
    return nlohmann::json::parse(slurp(dir + "/summary.json"));
  }
} // namespace

// Reals (NaN with payload, -0, subnormal, +-inf, extremes), integers (the
// int64 range), texts (empty, multi-line, NUL inside, UTF-8), empty arrays
// and nested groups come back from the HDF5 file exactly.
TEST(StateFile, RoundTripIsBitwise)
{
  const std::string   dir = fresh_directory("state_file_round_trip");
  StateArchive        a;
  double              payload_nan;
  const std::uint64_t bits = 0x7ff8dead0000beefULL;
  std::memcpy(&payload_nan, &bits, sizeof bits);
  a.put_reals("sph/particles/position",
              {0.1,
               -0.,
               std::numeric_limits<double>::denorm_min(),
               std::numeric_limits<double>::infinity(),
               -std::numeric_limits<double>::infinity(),
               std::numeric_limits<double>::max(),
               payload_nan,
               1. / 3.});
  a.put_reals("sph/empty", {});
  a.put_real("fem/time", 0.0123456789012345678);
  a.put_integers("sph/particles/id",
                 {0,
                  -1,
                  std::numeric_limits<std::int64_t>::min(),
                  std::numeric_limits<std::int64_t>::max()});
  a.put_integers("coupling/none", {});
  a.put_text("run/parameters", "set a = 1\nsubsection B\n  set c = x\nend\n");
  a.put_text("run/empty", "");
  a.put_text("run/nul", std::string("a\0b", 3));
  a.put_text("run/utf8", "700 °C");
  a.put_text("top", "a dataset in the root group");
  const std::string path = dir + "/state.h5";
  write_state_file(path, a);
  EXPECT_FALSE(
    std::filesystem::exists(path + ".tmp." + std::to_string(::getpid())));
  const StateArchive b = read_state_file(path);
  expect_bitwise_equal(a, b);
  EXPECT_EQ(b.text("run/nul").size(), 3u);
  EXPECT_TRUE(b.reals("sph/empty").empty());

  // A second write replaces the file whole.
  StateArchive c;
  c.put_real("only", 1.);
  write_state_file(path, c);
  EXPECT_EQ(read_state_file(path).n_entries(), 1u);
}

TEST(StateFile, MissingOrForeignFileThrows)
{
  const std::string dir = fresh_directory("state_file_foreign");
  EXPECT_THROW(read_state_file(dir + "/none.h5"), std::runtime_error);
  write_text(dir + "/text.h5", "not HDF5\n");
  EXPECT_THROW(read_state_file(dir + "/text.h5"), std::runtime_error);
}

// The acceptance test of checkpoint/restart: uninterrupted, and killed
// (SIGKILL) after its first checkpoint then restarted, the same coupled
// casting ends in the same state bit for bit: the final checkpoints (every
// particle array, the mould temperature, ledgers, series rows), the last
// ParaView files, the CSV series and summary.json (but for wall time and
// memory).
TEST(Restart, KilledCoupledRunContinuesBitwise)
{
  const std::string dir = fresh_directory("restart_killed");
  const double      end = 0.04;
  write_text(dir + "/case.prm", coupled_case(end, 0.01));
  const auto full = run_sphcast("run case.prm --threads 1 --output full", dir);
  ASSERT_EQ(full.exit_status, 0) << full.out << full.err;

  const std::string part = dir + "/part";
  ASSERT_TRUE(
    run_and_kill_when({"run", "case.prm", "--threads", "1", "--output", "part"},
                      dir,
                      part + "/checkpoint/checkpoint.h5"))
    << "the run ended before it could be killed";
  const StateArchive at_kill =
    read_state_file(part + "/checkpoint/checkpoint.h5");
  const double t_kill = at_kill.real("sph/time");
  EXPECT_GT(t_kill, 0.);
  EXPECT_LT(t_kill, 0.5 * end);
  EXPECT_FALSE(std::filesystem::exists(part + "/summary.json"));

  const auto restarted =
    run_sphcast("run case.prm --threads 1 --restart part", dir);
  ASSERT_EQ(restarted.exit_status, 0) << restarted.out << restarted.err;
  EXPECT_NE(restarted.out.find("restart from"), std::string::npos)
    << restarted.out;

  const StateArchive a =
    read_state_file(dir + "/full/checkpoint/checkpoint.h5");
  const StateArchive b = read_state_file(part + "/checkpoint/checkpoint.h5");
  EXPECT_EQ(a.real("sph/time"), b.real("sph/time"));
  EXPECT_GT(a.reals("sph/particles/position").size(), 0u);
  EXPECT_GT(a.reals("fem/temperature").size(), 0u);
  expect_bitwise_equal(a, b, {"run/wall_time_s"});

  for (const char *f : {"ledger.csv", "thermal.csv", "mould_probes.csv"})
    EXPECT_EQ(slurp(dir + "/full/" + f), slurp(part + "/" + f)) << f;
  for (const char *f : {"particles.pvd", "mould.pvd"})
    EXPECT_EQ(undated(dir + "/full/" + f), undated(part + "/" + f)) << f;
  const auto last_vtu = [](const std::string &d, const std::string &stem) {
    std::string last;
    for (const auto &e : std::filesystem::directory_iterator(d))
      {
        const std::string n = e.path().filename().string();
        if (n.rfind(stem + "_", 0) == 0 && n > last)
          last = n;
      }
    return last;
  };
  const std::string pv = last_vtu(dir + "/full", "particles");
  ASSERT_FALSE(pv.empty());
  EXPECT_EQ(pv, last_vtu(part, "particles"));
  EXPECT_EQ(undated(dir + "/full/" + pv), undated(part + "/" + pv));
  const std::string mv = last_vtu(dir + "/full", "mould");
  EXPECT_EQ(undated(dir + "/full/" + mv), undated(part + "/" + mv)) << mv;

  auto sa = read_summary(dir + "/full"), sb = read_summary(part);
  for (const char *volatile_key : {"wall_time_s",
                                   "particle_steps_per_second",
                                   "peak_memory_bytes",
                                   "bytes_per_particle",
                                   "profile"})
    {
      sa.erase(volatile_key);
      sb.erase(volatile_key);
    }
  EXPECT_EQ(sa.dump(1), sb.dump(1));
  EXPECT_EQ(sb["status"], "completed");
  // The restarted part of the run froze particles (ParticleKind::frozen
  // = 2): what the restart carried over includes kinds changing.
  auto n_frozen = [](const StateArchive &s) {
    const auto &kind = s.integers("sph/particles/kind");
    return std::count(kind.begin(), kind.end(), 2);
  };
  EXPECT_GT(n_frozen(b), n_frozen(at_kill));
  EXPECT_GT(sb["frozen_particles"].get<long>(), 0);
  EXPECT_LT(sb["energy_balance_relative_error"].get<double>(), 1e-10);

  // A restart of a different physics is refused before anything is
  // written: one line, exit 2.
  const auto refused =
    run_sphcast("run case.prm --restart full --output refused "
                "--set 'Coupling/Interfacial heat transfer coefficient=6000'",
                dir);
  EXPECT_EQ(refused.exit_status, 2) << refused.out << refused.err;
  EXPECT_NE(refused.err.find("Coupling/Interfacial heat transfer coefficient"),
            std::string::npos)
    << refused.err;
  EXPECT_NE(refused.err.find("differs from the case of the checkpoint"),
            std::string::npos)
    << refused.err;
  EXPECT_EQ(std::count(refused.err.begin(), refused.err.end(), '\n'), 1)
    << refused.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/refused"));
  const auto no_checkpoint = run_sphcast("run case.prm --restart nowhere", dir);
  EXPECT_EQ(no_checkpoint.exit_status, 2) << no_checkpoint.err;
  // Only `run` continues from a checkpoint.
  EXPECT_EQ(run_sphcast("mould case.prm --restart full", dir).exit_status, 2);
}

// A run that its health check stops (here a leak through the floor) keeps
// the last checkpoint it wrote before the failure and says where it is.
TEST(Restart, FailedRunKeepsTheLastGoodCheckpoint)
{
  const std::string dir = fresh_directory("restart_failed_run");
  write_text(
    dir + "/case.prm",
    "set Dimension = 2\nset Case name = leak\n"
    "subsection Time\n  set End time = 1\n  set Time step = 0.01\nend\n"
    "subsection Output\n  set Interval = 0.5\n"
    "  set Probe interval = 0.1\n  set Checkpoint step interval = 1\nend\n"
    "subsection Geometry\n  set Particle spacing = 0.002\n"
    "  set Container boxes = 0,0 : 0.04,0.04\n"
    "  set Fluid boxes = 0,0 : 0.02,0.03\nend\n"
    "subsection Flow\n  set Sound speed = 0.05\n"
    "  set CFL acoustic = 0.5\n  set CFL force = 0.5\nend\n");
  const auto r = run_sphcast("run case.prm --output out", dir);
  EXPECT_EQ(r.exit_status, 1) << r.out << r.err;
  const auto        s = read_summary(dir + "/out");
  const std::string f = s["failure"];
  EXPECT_NE(f.find("the last good checkpoint is"), std::string::npos) << f;
  EXPECT_NE(f.find("checkpoint.h5"), std::string::npos) << f;
  const StateArchive last =
    read_state_file(dir + "/out/checkpoint/checkpoint.h5");
  EXPECT_LT(last.real("sph/time"), s["end_time_s"].get<double>());
  EXPECT_EQ(last.integer("sph/steps") + 1, s["steps"].get<long>());
}

// Issue 6: the implicit scheme on a flowing, pouring, solidifying scene.
// Every coupling step redoes its SPH sub-steps and FEM step from a snapshot
// until the mould temperatures the melt sees converge; the ledger still
// closes to 1e-10 per coupling step.
TEST(ImplicitCoupling, FlowingSceneConverges)
{
  const std::string dir = fresh_directory("implicit_flowing");
  write_text(dir + "/case.prm", coupled_case(0.02, 0.));
  const auto r =
    run_sphcast("run case.prm --output out --set Coupling/Scheme=Implicit",
                dir);
  ASSERT_EQ(r.exit_status, 0) << r.out << r.err;
  const auto s = read_summary(dir + "/out");
  ASSERT_TRUE(s.contains("coupling_iterations")) << s.dump(1);
  const auto &it = s["coupling_iterations"];
  EXPECT_EQ(it["unconverged_steps"].get<int>(), 0) << it;
  EXPECT_GE(it["mean_per_step"].get<double>(), 1.) << it;
  EXPECT_LE(it["max_per_step"].get<int>(), 30) << it;
  EXPECT_GT(s["fluid_particles"].get<long>(), 100);
  EXPECT_LT(s["energy_balance_relative_error"].get<double>(), 1e-10);
  EXPECT_LT(s["mass_balance_relative_error"].get<double>(), 1e-12);
}
