// The cases of `sphcast verify`, at the resolution `--quick` uses: every
// row (value against analytic reference, tolerance) must hold. The command
// and these tests call the same functions, so they cannot disagree.
#include "verification_cases.h"

#include <gtest/gtest.h>

namespace
{
  void
  expect_case_passes(const std::string &name)
  {
    for (const auto &c : sphcast::verification_cases())
      if (c.name == name)
        {
          const auto rows = c.run(true);
          ASSERT_FALSE(rows.empty());
          for (const auto &r : rows)
            EXPECT_TRUE(r.passed())
              << r.case_name << ": " << r.quantity << " = " << r.value
              << " against " << r.reference << ", error " << r.error
              << " > tolerance " << r.tolerance;
          return;
        }
    FAIL() << "no verification case " << name;
  }
} // namespace

TEST(Verification, CoupledHalfSpacesA356OnH13)
{
  expect_case_passes("coupled_half_spaces_a356_h13");
}

TEST(Verification, CoupledHalfSpacesA356OnSand)
{
  expect_case_passes("coupled_half_spaces_a356_sand");
}

TEST(Verification, CoupledHalfSpacesA356OnH13ThroughHtc5000)
{
  expect_case_passes("coupled_half_spaces_a356_h13_htc5000");
}

TEST(Verification, CoupledCompositeWallA356OnH13)
{
  expect_case_passes("coupled_composite_wall_a356_h13");
}

TEST(Verification, CoupledFillingA356IntoH13)
{
  expect_case_passes("coupled_filling_a356_h13");
}

TEST(Verification, CoupledChillBesideSandThroughHtc1e5)
{
  expect_case_passes("coupled_chill_sand_htc1e5");
}
