// The flow's side of solidification: the per-particle viscosity that the
// heat module fills from the mushy-zone model, and frozen melt acting as a
// fixed no-slip solid (Particles::viscosity, ParticleKind::frozen).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <memory>
#include <sphcast/sph/heat/heat_physics_module.h>
#include <sphcast/sph/simulation.h>
#include <sphcast/verification/flow_reference_scenes.h>
#include <sphcast/verification/heat_reference_scenes.h>

using namespace sphcast::sph;

namespace
{
  constexpr double L = 1e-3, F = 1e-4, rho0 = 1000., mu_liquid = 1e-3;

  /// Periodic 2D channel of width L driven by the body force F along x.
  SceneSettings
  channel(const int n)
  {
    const double  dp = L / n, Lx = 10 * dp;
    SceneSettings s;
    s.dimension        = 2;
    s.particle_spacing = dp;
    s.materials[0]     = FluidMaterial{rho0, mu_liquid};
    s.domain           = Box{{0, 0, 0}, {Lx, L, 0}};
    s.periodic         = {true, false, false};
    s.solid_boxes.push_back(Box{{0, -1, 0}, {Lx, 0, 0}});
    s.solid_boxes.push_back(Box{{0, L, 0}, {Lx, 1, 0}});
    s.fluid_blocks.push_back({Box{{0, 0, 0}, {Lx, L, 0}}, 0, {}});
    // Morris et al. (1997) ask c0^2 >> nu V/L: 0.1 m/s covers the mushy
    // viscosity (the liquid channel tests use 2e-2 at nu = 1e-6).
    s.sound_speed = 0.1;
    s.gravity     = {F, 0, 0};
    return s;
  }

  /// A melt with constant properties, mu = mu_liquid, solidifying between
  /// 500 K and 600 K by the lever rule, Krieger–Dougherty mushy viscosity,
  /// adiabatic walls: a uniform temperature stays put, and so does the
  /// viscosity.
  HeatSettings
  mushy_melt(const double T0)
  {
    return reference::mushy_melt_settings(
      rho0, mu_liquid, T0, MushyViscosityModel::krieger_dougherty1959);
  }

  /// Relative L2 error of u_x against Poiseuille at nu.
  double
  l2_error(const Simulation<2> &sim, const double nu)
  {
    const auto &p  = sim.particles();
    double      e2 = 0., r2 = 0.;
    for (std::size_t i = 0; i < p.n_particles(); ++i)
      if (p.kind[i] == ParticleKind::fluid)
        {
          const double ve =
            reference::poiseuille_velocity(p.position[i][1], sim.time(), nu);
          e2 += std::pow(p.velocity[i][0] - ve, 2);
          r2 += ve * ve;
        }
    return std::sqrt(e2 / r2);
  }
} // namespace

// A mushy channel (solid fraction ~0.5, mu raised ~10x by Krieger–Dougherty)
// must follow Poiseuille start-up at the mushy viscosity the heat module
// computed, not at the liquid one: the per-particle viscosity reaches the
// viscous term and the viscous step limit.
TEST(FlowSolidification, MushyChannelFollowsPoiseuilleAtMushyViscosity)
{
  auto scene                   = channel(20);
  scene.heat_enabled           = true;
  scene.solidification_enabled = true;
  Simulation<2> sim(scene);
  auto module = std::make_shared<HeatPhysicsModule<2>>(mushy_melt(570.));
  sim.add_module(module);
  const auto &p = sim.particles();
  ASSERT_EQ(p.viscosity.size(), p.n_particles());
  double mu_m = 0.;
  for (std::size_t i = 0; i < p.n_particles(); ++i)
    if (p.kind[i] == ParticleKind::fluid)
      {
        ASSERT_EQ(p.viscosity[i], module->solver().viscosity(p, i));
        mu_m = p.viscosity[i];
      }
  std::printf("  mushy viscosity %.4e Pa s (%.2f x liquid), f_s %.3f\n",
              mu_m,
              mu_m / mu_liquid,
              p.solid_fraction[p.n_particles() / 2]);
  ASSERT_GT(mu_m, 5. * mu_liquid);
  const double nu_m = mu_m / rho0;
  // Times in units of the mushy diffusion time L^2/nu_m.
  for (const double tau : {0.05, 0.2, 1.0})
    {
      while (sim.time() < tau * L * L / nu_m)
        sim.step();
      const double e_mushy  = l2_error(sim, nu_m);
      const double e_liquid = l2_error(sim, mu_liquid / rho0);
      std::printf("  t = %.4f s: L2 vs mushy %.4f, vs liquid %.3f\n",
                  sim.time(),
                  e_mushy,
                  e_liquid);
      EXPECT_LT(e_mushy, 0.02);
      // The liquid solution is a different flow: the test can tell.
      EXPECT_GT(e_liquid, 0.2);
    }
  EXPECT_EQ(sim.diagnostics().n_leaked, 0u);
}

// Frozen melt is a fixed no-slip solid for the flow (an Adami dummy wall
// whose pressure and velocity are extrapolated from the liquid): a frozen
// shell under a collapsing column stays where it is, at rest, the liquid
// flows over it without entering it, and its mass stays in the ledger.
TEST(FlowSolidification, FrozenParticlesDoNotMove)
{
  SceneSettings s;
  s.dimension        = 2;
  const double a     = 0.04;
  const double dp    = a / 20;
  s.particle_spacing = dp;
  s.containers.push_back({Box{{0, 0, 0}, {4 * a, 2 * a, 0}}, false});
  s.fluid_blocks.push_back({Box{{0, 0, 0}, {a, 2 * a, 0}}, 0, {}});
  s.materials[0] = FluidMaterial{1000., 1e-3};
  Simulation<2> sim(s);
  auto         &p = sim.particles();
  // Freeze a shell on the floor, as update_coherency() does (kind, zero
  // velocity and acceleration): the bottom three rows of the column's front
  // half, where the melt meets the cold floor first. The collapsing column
  // flows over it and round its corner.
  std::vector<std::uint64_t> frozen_ids;
  for (std::size_t i = 0; i < p.n_particles(); ++i)
    if (p.kind[i] == ParticleKind::fluid && p.position[i][0] > 0.5 * a &&
        p.position[i][1] < 3 * dp)
      {
        p.kind[i]         = ParticleKind::frozen;
        p.velocity[i]     = Vec<2>();
        p.acceleration[i] = Vec<2>();
        frozen_ids.push_back(p.id[i]);
      }
  ASSERT_EQ(frozen_ids.size(), 30u);
  std::vector<Vec<2>> x0;
  {
    std::vector<std::pair<std::uint64_t, Vec<2>>> by_id;
    for (std::size_t i = 0; i < p.n_particles(); ++i)
      if (p.kind[i] == ParticleKind::frozen)
        by_id.emplace_back(p.id[i], p.position[i]);
    std::sort(by_id.begin(), by_id.end(), [](auto &l, auto &r) {
      return l.first < r.first;
    });
    for (auto &e : by_id)
      x0.push_back(e.second);
  }
  const double m0 = sim.diagnostics().mass_inside;
  // The shell's particle centres span [a/2 + dp/2, a - dp/2] x [dp/2,
  // 5 dp/2]; a liquid particle in that hull is half a spacing behind the
  // shell's face, the same criterion as a leak through a wall.
  std::size_t entered = 0;
  double      max_ke  = 0.;
  while (sim.time() < 0.15)
    {
      sim.step();
      max_ke = std::max(max_ke, sim.diagnostics().kinetic_energy);
      for (std::size_t i = 0; i < p.n_particles(); ++i)
        if (p.kind[i] == ParticleKind::fluid &&
            p.position[i][0] > 0.5 * a + 0.5 * dp &&
            p.position[i][0] < a - 0.5 * dp && p.position[i][1] < 2.5 * dp)
          ++entered;
    }
  std::vector<std::pair<std::uint64_t, Vec<2>>> by_id;
  for (std::size_t i = 0; i < p.n_particles(); ++i)
    if (p.kind[i] == ParticleKind::frozen)
      {
        EXPECT_EQ(norm(p.velocity[i]), 0.);
        by_id.emplace_back(p.id[i], p.position[i]);
      }
  std::sort(by_id.begin(), by_id.end(), [](auto &l, auto &r) {
    return l.first < r.first;
  });
  ASSERT_EQ(by_id.size(), x0.size());
  for (std::size_t k = 0; k < x0.size(); ++k)
    EXPECT_EQ(norm(by_id[k].second - x0[k]), 0.) << "frozen particle moved";
  const auto d = sim.diagnostics();
  std::printf("  frozen shell: liquid particle-steps inside %zu, max KE %.3e\n",
              entered,
              max_ke);
  // The column did collapse around the block.
  EXPECT_GT(max_ke, 1e-3);
  EXPECT_EQ(entered, 0u);
  EXPECT_NEAR(d.mass_inside, m0, 1e-12 * m0);
  EXPECT_EQ(d.n_leaked, 0u);
}
