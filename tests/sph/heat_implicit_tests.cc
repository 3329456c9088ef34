// The implicit (backward Euler) heat step: the slab, Stefan and chill
// references at the explicit scheme's tolerances in far fewer steps, energy
// to round-off with latent heat, and the step control.
#include "heat_test_scenes.h"

#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <sphcast/sph/heat/implicit_step_control.h>
#include <sphcast/sph/heat/thermal_solver.h>

using namespace sphcast::sph;
using namespace sphcast::sph::heat_test;

namespace
{
  constexpr ThermalIntegration implicit_euler =
    ThermalIntegration::implicit_euler;
  constexpr ThermalIntegration explicit_euler =
    ThermalIntegration::explicit_euler;
} // namespace



TEST(HeatImplicit, SlabWithinOnePercentInFewerSteps)
{
  // The slab series at 40 particles across (HeatConductionSlab's case),
  // side by side with the explicit scheme.
  for (const double fo : {0.02, 0.1})
    {
      SceneCost explicit_cost{}, implicit_cost{};
      const auto [e_explicit, l2_explicit] =
        slab_error(40, fo, &explicit_cost, explicit_euler);
      const auto [e_implicit, l2_implicit] =
        slab_error(40, fo, &implicit_cost, implicit_euler);
      std::printf("slab Fo=%.2f: explicit max error %.4e in %lu steps, "
                  "implicit %.4e in %lu steps\n",
                  fo,
                  e_explicit,
                  static_cast<unsigned long>(explicit_cost.n_steps),
                  e_implicit,
                  static_cast<unsigned long>(implicit_cost.n_steps));
      // HeatConductionSlab's tolerance for the explicit scheme.
      EXPECT_LT(e_implicit, 0.01) << "Fo = " << fo;
      // The jump at t = 0 holds the first steps short; later they grow.
      EXPECT_LT(implicit_cost.n_steps * (fo > 0.05 ? 5 : 1),
                explicit_cost.n_steps);
    }
}



TEST(HeatImplicit, StefanFrontWithinThreePercent)
{
  for (const double St : {0.1, 1.0})
    {
      SceneCost explicit_cost{}, implicit_cost{};
      const auto [x25, x50] = stefan_error(St, 40, &explicit_cost);
      const auto [e25, e50] =
        stefan_error(St, 40, &implicit_cost, implicit_euler);
      std::printf("Stefan St=%.1f n=40: implicit front error %.4f at s=l/4, "
                  "%.4f at s=l/2 in %lu steps (explicit %.4f, %.4f in %lu)\n",
                  St,
                  e25,
                  e50,
                  static_cast<unsigned long>(implicit_cost.n_steps),
                  x25,
                  x50,
                  static_cast<unsigned long>(explicit_cost.n_steps));
      EXPECT_LT(std::abs(e25), 0.03) << "St = " << St;
      EXPECT_LT(std::abs(e50), 0.03) << "St = " << St;
      EXPECT_LT(implicit_cost.n_steps * (St < 0.5 ? 10 : 2),
                explicit_cost.n_steps);
    }
}



TEST(HeatImplicit, CopperChillKeepsEnergyAndTheMaximumPrinciple)
{
  // SolidificationHardCases.CopperChillAgainstA356 implicitly: A356 at
  // 680 °C on copper at 25 °C, freezing at the face in the first steps.
  const auto f = copper_chill_against_a356(3.0, implicit_euler);
  const auto g = copper_chill_against_a356(3.0, explicit_euler);
  ASSERT_TRUE(f.sane);
  constexpr double C = 273.15;
  EXPECT_GT(f.T_lo, 25. + C - 0.5);
  EXPECT_LT(f.T_hi, 680. + C + 0.5);
  // Energy exact whatever Newton left: the step's heat is added as in the
  // explicit scheme.
  EXPECT_LT(std::abs(f.ledger), 1e-12);
  EXPECT_EQ(f.f_near, 1.);
  std::printf("copper chill implicit: %u steps (explicit %u), mean f_s %.4f "
              "(explicit %.4f), ledger %.2e\n",
              f.n_steps,
              g.n_steps,
              f.mean_solid_fraction,
              g.mean_solid_fraction,
              f.ledger);
  EXPECT_NEAR(f.mean_solid_fraction, g.mean_solid_fraction, 0.01);
  EXPECT_LT(f.n_steps * 5, g.n_steps);
}



TEST(HeatImplicit, StepControlFollowsTheErrorEstimate)
{
  ImplicitStepControl control(1e-3);
  EXPECT_FALSE(control.has_temperature_scale());
  control.set_temperature_scale(100.); // 0.1 K
  EXPECT_NEAR(control.tolerance(), 0.1, 1e-15);
  EXPECT_EQ(control.next_step(0.01), 0.01);
  control.record_step(0.01, 0.1 / 4., true); // a quarter: 0.9 * 2 = 1.8
  EXPECT_NEAR(control.next_step(0.01), 0.018, 1e-15);
  control.record_step(0.02, 0., true); // no error: doubled
  EXPECT_NEAR(control.next_step(0.01), 0.04, 1e-15);
  control.record_step(0.04, 100., true); // far off: a fifth
  EXPECT_NEAR(control.next_step(0.01), 0.008, 1e-15);
  control.record_step(0.04, 0.01, false); // Newton failed: half
  EXPECT_NEAR(control.next_step(0.01), 0.02, 1e-15);
  EXPECT_EQ(control.n_unconverged_steps(), 1u);
  control.reset();
  EXPECT_EQ(control.next_step(0.01), 0.01);
  EXPECT_THROW(ImplicitStepControl(0.), std::invalid_argument);
}
