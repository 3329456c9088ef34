// Cavity boundaries of a mould coupled to the melt: a name the mesh does
// not have, or a cavity boundary that also carries a `Boundary N`
// condition, is bad input (exit status 2, the parameter named, nothing
// written), not a failure of the coupling later on.
#include <command_runner.h>
#include <filesystem>
#include <gtest/gtest.h>

using namespace sphcast::testing;

namespace
{
  /// Run the user guide's coupled case with @p set in a fresh directory
  /// @p name; expect nothing written there.
  CommandResult
  run_guide_case(const std::string &name, const std::string &set)
  {
    const std::string dir = fresh_directory(name);
    const auto r = run_sphcast("run '" + std::string(SPHCAST_SOURCE_DIR) +
                                 "/input/guide_step_plate_2d.prm' --output out "
                                 "--set 'Time/End time=0.001' --set '" +
                                 set + "'",
                               dir);
    EXPECT_FALSE(std::filesystem::exists(dir + "/out"));
    return r;
  }
} // namespace

TEST(CoupledMouldInput, CavityBoundaryMissingFromTheMeshIsRefused)
{
  const auto r =
    run_guide_case("cavity_missing", "Mould/Cavity boundaries=wall");
  EXPECT_EQ(r.exit_status, 2) << r.err;
  EXPECT_NE(r.err.find("Mould/Cavity boundaries"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no boundary group 'wall'"), std::string::npos) << r.err;
}

TEST(CoupledMouldInput, CavityBoundaryWithItsOwnConditionIsRefused)
{
  const auto r =
    run_guide_case("cavity_twice", "Mould/Cavity boundaries=cavity,outer");
  EXPECT_EQ(r.exit_status, 2) << r.err;
  EXPECT_NE(r.err.find("Mould/Boundary 1/Name"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'outer' is a cavity boundary"), std::string::npos)
    << r.err;
}
