// Heat conduction while the melt flows, its rates held over the flow steps
// between evaluations (HeatSettings::evaluation_displacement): a hot column
// collapsing between cold walls loses the heat it loses when conduction is
// evaluated every step, to within 1 %, with a third of the evaluations or
// fewer, and its energy ledger still closes to round-off.
#include "heat_test_scenes.h"

#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <memory>
#include <sphcast/sph/heat/heat_physics_module.h>
#include <sphcast/sph/simulation.h>

using namespace sphcast::sph;

namespace
{
  constexpr double a = 0.04, T_melt = 400., T_wall = 300.;

  struct HotDamBreak
  {
    std::unique_ptr<Simulation<2>>        sim;
    std::shared_ptr<HeatPhysicsModule<2>> heat;
  };

  /// A 2a x 2a column of a constant-property melt (alpha = 1e-4 m^2/s, so
  /// that 0.15 s moves heat across a few h) at 400 K collapsing in a 4a x 3a
  /// tank whose walls stay at 300 K, a/20 spacing; conduction evaluated
  /// at @p share of h of motion, or every step at 0.
  HotDamBreak
  hot_dam_break(const double share)
  {
    SceneSettings s;
    s.dimension        = 2;
    s.particle_spacing = a / 20;
    s.containers.push_back({Box{{0, 0, 0}, {4 * a, 3 * a, 0}}, false});
    s.fluid_blocks.push_back({Box{{0, 0, 0}, {a, 2 * a, 0}}, 0, {}});
    s.materials[0] = FluidMaterial{1000., 1e-3};
    HeatSettings h;
    h.enabled                 = true;
    h.initial_temperature     = T_melt;
    h.melt                    = heat_test::constant_material(1000., 50., 500.);
    h.wall.type               = ThermalWallType::fixed_temperature;
    h.wall.temperature        = T_wall;
    h.evaluation_displacement = share;
    HotDamBreak d;
    d.sim  = std::make_unique<Simulation<2>>(s);
    d.heat = std::make_shared<HeatPhysicsModule<2>>(h);
    d.sim->add_module(d.heat);
    return d;
  }
} // namespace

TEST(HeatRateHold, FlowingMeltLosesTheHeatOfEveryStepEvaluation)
{
  HotDamBreak held = hot_dam_break(0.1), every = hot_dam_break(0.);
  while (every.sim->time() < 0.15)
    every.sim->step();
  while (held.sim->time() < 0.15)
    held.sim->step();
  const auto  &le      = every.heat->solver().ledger();
  const auto  &lh      = held.heat->solver().ledger();
  const double q_every = le.heat_to_walls, q_held = lh.heat_to_walls;
  // The flow does not see the temperature (constant viscosity): both runs
  // take the same steps, and the temperatures can be compared by id.
  ASSERT_EQ(every.sim->n_steps(), held.sim->n_steps());
  const auto &pe = every.sim->particles(), &ph = held.sim->particles();
  ASSERT_EQ(pe.n_particles(), ph.n_particles());
  double worst = 0.;
  for (std::size_t i = 0; i < pe.n_particles(); ++i)
    if (pe.kind[i] == ParticleKind::fluid)
      {
        ASSERT_EQ(pe.id[i], ph.id[i]);
        worst =
          std::max(worst, std::abs(pe.temperature[i] - ph.temperature[i]));
      }
  const auto [n_evaluated, n_held] = held.heat->n_rate_steps();
  std::printf("rate hold: heat to walls %.6g J/m (every step %.6g), worst "
              "particle %.3g K, %lu evaluations of %lu steps\n",
              q_held,
              q_every,
              worst,
              n_evaluated,
              n_evaluated + n_held);
  // The column touches the walls from the start: a heat loss to compare.
  EXPECT_GT(q_every, 0.);
  EXPECT_LT(std::abs(q_held / q_every - 1.), 0.01);
  EXPECT_LT(worst / (T_melt - T_wall), 0.01);
  EXPECT_EQ(every.heat->n_rate_steps().second, 0u);
  EXPECT_LT(3 * n_evaluated, n_evaluated + n_held);
  EXPECT_LT(std::abs(lh.relative_imbalance()), 1e-12);
}
