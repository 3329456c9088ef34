// `sphcast mould`: a stand-alone mould run completes with its outputs, and
// mesh problems are rejected before anything is written.
#include <command_runner.h>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

using namespace sphcast::testing;

namespace
{
  const std::string source = SPHCAST_SOURCE_DIR;

  std::string
  case_text(const std::string &mesh_lines)
  {
    return "set Dimension = 2\nset Case name = t\n"
           "subsection Time\n set End time = 2\n set Time step = 1\nend\n"
           "subsection Mould\n subsection Mesh\n" +
           mesh_lines + " end\nend\n";
  }

  void
  expect_mesh_rejected(const std::string              &test,
                       const std::string              &mesh_lines,
                       const std::vector<std::string> &expected)
  {
    const std::string dir = fresh_directory(test);
    write_text(dir + "/case.prm", case_text(mesh_lines));
    const auto r = run_sphcast("mould case.prm", dir);
    EXPECT_EQ(r.exit_status, 2) << r.err;
    for (const auto &s : expected)
      EXPECT_NE(r.err.find(s), std::string::npos)
        << "missing '" << s << "' in: " << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/results"));
  }
} // namespace

TEST(MouldCommand, SandBlockRunsAndWritesItsOutputs)
{
  const std::string dir = fresh_directory("mould_sand_block");
  const auto        r   = run_sphcast("mould " + source +
                               "/input/mould_sand_block_2d.prm --set "
                                        "Time/End\\ time=4 --output out",
                             dir);
  ASSERT_EQ(r.exit_status, 0) << r.err << r.out;
  for (const char *f :
       {"summary.json", "parameters.prm", "log.txt", "mould.pvd"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/out/" + f)) << f;
  std::ifstream  in(dir + "/out/summary.json");
  nlohmann::json s = nlohmann::json::parse(in);
  for (const auto &key : common_summary_keys())
    EXPECT_TRUE(s.contains(key)) << key;
  EXPECT_EQ(s["dim"], 2);
  EXPECT_NEAR(s["end_time_s"].get<double>(), 4., 1e-12);
  EXPECT_GT(s["mould_dofs"].get<double>(), 0.);
  // The mould's stored energy changes by the heat that crossed its
  // boundaries, to solver tolerance.
  EXPECT_LT(std::abs(s["energy_balance_relative_error"].get<double>()), 1e-8);
}

TEST(MouldCommand, BadOverrideWritesNothing)
{
  const std::string dir = fresh_directory("mould_bad_override");
  const auto        r   = run_sphcast("mould " + source +
                               "/input/mould_sand_block_2d.prm --set "
                                        "Mould/Finite\\ element\\ degree=7 "
                                        "--output out",
                             dir);
  EXPECT_EQ(r.exit_status, 2) << r.err;
  EXPECT_NE(r.err.find("Finite element degree"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out"));
}

TEST(MouldCommand, MissingMeshFileIsRejected)
{
  expect_mesh_rejected("mould_missing_mesh",
                       "  set Source = file\n  set File = nowhere.msh\n",
                       {"case.prm", "Mould/Mesh/File", "nowhere.msh"});
}

TEST(MouldCommand, FileThatIsNotAMeshIsRejected)
{
  const std::string dir = fresh_directory("mould_not_a_mesh");
  write_text(dir + "/garbage.msh", "this is not a mesh\n1 2 3\n");
  write_text(dir + "/case.prm",
             case_text("  set Source = file\n  set File = garbage.msh\n"));
  const auto r = run_sphcast("mould case.prm", dir);
  EXPECT_EQ(r.exit_status, 2) << r.err;
  EXPECT_NE(r.err.find("Mould/Mesh/File"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/results"));
}

TEST(MouldCommand, MeshWithoutTheNamedGroupIsRejected)
{
  const std::string dir = fresh_directory("mould_missing_group");
  std::filesystem::copy_file(source + "/input/meshes/hpdc_die_2d.msh",
                             dir + "/die.msh");
  write_text(dir + "/case.prm",
             "set Dimension = 2\nset Case name = t\n"
             "subsection Time\n set End time = 1\n set Time step = 1\nend\n"
             "subsection Mould\n subsection Mesh\n  set Source = file\n"
             "  set File = die.msh\n end\n"
             " subsection Materials\n  set Assignment = die: h13_steel, "
             "insert: copper\n end\nend\n");
  const auto r = run_sphcast("mould case.prm", dir);
  EXPECT_EQ(r.exit_status, 2) << r.err;
  EXPECT_NE(r.err.find("insert"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/results"));
}
