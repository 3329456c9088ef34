// The heat module inside the flow engineer's Simulation: a thermal-only
// scene (flow disabled) in a container whose walls are held at T_w must
// reproduce the 2D square series solution and close the energy ledger.
#include "heat_test_scenes.h"

#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <memory>
#include <sphcast/sph/heat/heat_physics_module.h>
#include <sphcast/sph/scene_settings.h>
#include <sphcast/sph/simulation.h>

using namespace sphcast::sph;

TEST(HeatSimulation, ThermalOnlySquareInContainer)
{
  const double  l = 0.04, dp = l / 32., T0 = 900., T_w = 500.;
  SceneSettings scene;
  scene.particle_spacing = dp;
  scene.flow_enabled     = false;
  scene.heat_enabled     = true;
  scene.h_over_dp        = heat_test::h_over_dp;
  scene.materials        = {FluidMaterial{2500., 1e-3}};
  scene.containers.push_back({Box{{0., 0., 0.}, {l, l, 0.}}, false});
  scene.fluid_blocks.push_back({Box{{0., 0., 0.}, {l, l, 0.}}, 0, {}});
  scene.n_wall_layers = 3;

  HeatSettings heat;
  heat.enabled             = true;
  heat.initial_temperature = T0;
  heat.melt.name           = "constant";
  heat.melt.density        = 2500.;
  heat.melt.conductivity   = ThermalPropertyTable(100.);
  heat.melt.specific_heat  = ThermalPropertyTable(1000.);
  heat.wall.type           = ThermalWallType::fixed_temperature;
  heat.wall.temperature    = T_w;

  Simulation<2> sim(scene);
  auto          module = std::make_shared<HeatPhysicsModule<2>>(heat);
  sim.add_module(module);
  const double alpha = 100. / 2.5e6, t_end = 0.03 * l * l / alpha;
  while (sim.time() < t_end)
    sim.step();
  const auto &p = sim.particles();
  // Physics list: no flow terms in a thermal-only scene.
  for (const auto &name : sim.physics())
    EXPECT_TRUE(name != "momentum" && name != "continuity") << name;
  double e_max = 0.;
  for (std::size_t i = 0; i < p.n_particles(); ++i)
    if (p.kind[i] == ParticleKind::fluid)
      {
        const double exact =
          heat_test::slab_theta(p.position[i][0], sim.time(), alpha, l) *
          heat_test::slab_theta(p.position[i][1], sim.time(), alpha, l);
        e_max =
          std::max(e_max,
                   std::abs((p.temperature[i] - T_w) / (T0 - T_w) - exact));
      }
  std::printf("simulation square: %zu steps, max error %.4e\n",
              static_cast<std::size_t>(sim.n_steps()),
              e_max);
  EXPECT_LT(e_max, 0.01);
  EXPECT_LT(std::abs(module->solver().ledger().relative_imbalance()), 1e-12);
}
