// The free surface's history (FreeSurfaceHistory): each particle's time at
// the free surface, and the meetings of fronts with their place, time,
// temperature and solid fraction.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <memory>
#include <sphcast/sph/heat/heat_physics_module.h>
#include <sphcast/sph/simulation.h>
#include <sphcast/verification/heat_reference_scenes.h>

using namespace sphcast::sph;

namespace
{
  constexpr double dp = 5e-4;

  /// A 2D tank of width @p W [m] holding a block of melt @p H deep [m],
  /// viscous (0.5 Pa s) so that its lattice rests, its fill region the
  /// tank.
  SceneSettings
  resting_pool(const double W, const double H)
  {
    SceneSettings s;
    s.dimension        = 2;
    s.particle_spacing = dp;
    s.containers.push_back({Box{{0, 0, 0}, {W, 2 * H, 0}}, false});
    s.fluid_blocks.push_back({Box{{0, 0, 0}, {W, H, 0}}, 0, {}});
    s.materials[0] = FluidMaterial{1000., 0.5};
    s.fill_region  = Box{{0, 0, 0}, {W, 2 * H, 0}};
    return s;
  }
} // namespace

// A pool at rest for 0.1 s: its top row is at the free surface all the
// time (its normal up) and no particle below it ever is (the walls fill the
// support at the sides and below), and no fronts meet.
TEST(FreeSurfaceHistory, RestingPoolExposesItsTopRowOnly)
{
  const double  W = 0.01, H = 0.005, t_end = 0.1;
  Simulation<2> sim(resting_pool(W, H));
  while (sim.time() < t_end)
    sim.step();
  sim.record_free_surface();
  const FreeSurfaceHistory<2> *history = sim.free_surface_history();
  ASSERT_NE(history, nullptr);
  EXPECT_NEAR(history->last_sample_time(), sim.time(), 1e-12);
  const auto  &p        = sim.particles();
  std::size_t  n_top    = 0;
  double       min_top  = 1e9;
  double       max_rest = 0.;
  const double t_first  = sim.time() - t_end;
  for (std::size_t i = 0; i < p.n_particles(); ++i)
    {
      if (p.kind[i] != ParticleKind::fluid)
        continue;
      const auto &r = history->record(p.id[i]);
      EXPECT_TRUE(std::isnan(r.meeting_time));
      // The top row, but for the contact line: where the surface meets a
      // side wall, the wall above the melt fills the particle's support
      // and it does not read as free surface.
      const bool contact_line =
        p.position[i][0] < 2 * dp || p.position[i][0] > W - 2 * dp;
      if (p.position[i][1] > H - dp && !contact_line)
        {
          ++n_top;
          min_top = std::min(min_top, r.exposure);
          // Its outward normal points up.
          EXPECT_GT(r.normal[1], 0.9);
        }
      else if (p.position[i][1] < H - dp)
        max_rest = std::max(max_rest, r.exposure);
    }
  std::printf("resting pool: %zu top-row particles, least exposure %.4f s "
              "of %.4f s; largest below the top row %.4f s\n",
              n_top,
              min_top,
              sim.time(),
              max_rest);
  EXPECT_EQ(n_top, static_cast<std::size_t>(W / dp + 0.5) - 4);
  // Exposed from the first step's sample to the last.
  EXPECT_GT(min_top, t_end - 1e-3 + t_first);
  EXPECT_EQ(max_rest, 0.);
  EXPECT_EQ(history->n_meetings(), 0u);
}

// Two blocks of mushy melt (lever rule between 500 and 600 K with the
// solvent at 700 K: at 580 K, f_s = 2 (600 - 580)/(700 - 580) = 1/3)
// pushed at each other by pistons along a 4 mm channel without gravity,
// the left at 0.6 m/s, the right at 0.3 m/s. Where and when the fronts
// touch is measured directly (the first pair of particles of the two
// blocks closer than dp); the meeting must be recorded there, on both
// fronts over the channel's height, once they have closed the kernel
// support between them, with their temperature and solid fraction, and
// nowhere else: not on the rears, not on the channel's walls.
//
// The fronts touch 3.8 ms before the pistons' speeds say: each block's
// front runs about 20 % faster than its piston (docs/verification.md).
TEST(FreeSurfaceHistory, TwoFrontsMeetWhereAndWhenTheyCollide)
{
  const double  L = 0.06, Hc = 0.004, v1 = 0.6, v2 = 0.3, T0 = 580., c0 = 20.;
  SceneSettings s;
  s.dimension        = 2;
  s.particle_spacing = dp;
  s.containers.push_back({Box{{-0.01, 0, 0}, {L + 0.01, Hc, 0}}, false});
  s.fluid_blocks.push_back({Box{{0, 0, 0}, {0.02, Hc, 0}}, 0, {v1, 0, 0}});
  s.fluid_blocks.push_back({Box{{0.04, 0, 0}, {L, Hc, 0}}, 0, {-v2, 0, 0}});
  // Pushed from behind at their speeds, as by the melt of two runners.
  s.pistons.push_back(
    {Box{{-0.004, 0, 0}, {0, Hc, 0}}, {1, 0, 0}, {{0., v1}, {1., v1}}});
  s.pistons.push_back(
    {Box{{L, 0, 0}, {L + 0.004, Hc, 0}}, {-1, 0, 0}, {{0., v2}, {1., v2}}});
  s.materials[0]           = FluidMaterial{1000., 1e-3};
  s.gravity                = {0, 0, 0};
  s.sound_speed            = c0;
  s.slip                   = SlipCondition::free_slip;
  s.fill_region            = Box{{0, 0, 0}, {L, Hc, 0}};
  s.heat_enabled           = true;
  s.solidification_enabled = true;
  Simulation<2> sim(s);
  sim.add_module(
    std::make_shared<HeatPhysicsModule<2>>(reference::mushy_melt_settings(
      1000., 1e-3, T0, MushyViscosityModel::none)));

  const double t_meet = 0.02 / (v1 + v2), x_meet = 0.02 + v1 * t_meet;
  // Where and when the fronts touch, measured directly: the first step at
  // which a particle of one block comes within dp of one of the other.
  const auto       &p0 = sim.particles();
  std::vector<char> left(p0.n_particles(), 0);
  for (std::size_t i = 0; i < p0.n_particles(); ++i)
    left[p0.id[i]] = p0.position[i][0] < 0.03;
  double t_touch = std::nan(""), x_touch = std::nan("");
  while (sim.time() < t_meet + 0.04 / c0)
    {
      sim.step();
      const auto &q = sim.particles();
      if (!std::isnan(t_touch))
        continue;
      for (std::size_t i = 0; i < q.n_particles(); ++i)
        for (std::size_t j = 0; j < q.n_particles(); ++j)
          if (q.kind[i] == ParticleKind::fluid &&
              q.kind[j] == ParticleKind::fluid && left[q.id[i]] &&
              !left[q.id[j]] && norm(q.position[i] - q.position[j]) < dp &&
              std::isnan(t_touch))
            {
              t_touch = sim.time();
              x_touch = 0.5 * (q.position[i][0] + q.position[j][0]);
            }
    }
  const FreeSurfaceHistory<2> &history = *sim.free_surface_history();
  const auto                  &p       = sim.particles();
  std::size_t                  n_met = 0, n_left = 0, n_right = 0;
  double t_lo = 1e9, t_hi = 0., x_lo = 1e9, x_hi = 0., max_exposure = 0.;
  for (std::size_t i = 0; i < p.n_particles(); ++i)
    {
      if (p.kind[i] != ParticleKind::fluid)
        continue;
      const auto &r = history.record(p.id[i]);
      if (std::isnan(r.meeting_time))
        continue;
      ++n_met;
      // Which front: the left one faces +x.
      (r.normal[0] > 0. ? n_left : n_right) += 1;
      t_lo = std::min(t_lo, r.meeting_time);
      t_hi = std::max(t_hi, r.meeting_time);
      x_lo = std::min(x_lo, r.meeting_position[0]);
      x_hi = std::max(x_hi, r.meeting_position[0]);
      EXPECT_NEAR(r.meeting_temperature, T0, 1e-9);
      EXPECT_NEAR(r.meeting_solid_fraction, 1. / 3., 1e-9);
      max_exposure = std::max(max_exposure, r.exposure);
    }
  std::printf("two fronts: touched at %.2f ms, x = %.2f mm (at the pistons' "
              "speeds: %.2f ms, %.2f mm); %zu particles met (%zu of the left "
              "front, %zu of the right) at t = %.2f-%.2f ms, x = %.2f-%.2f "
              "mm; largest exposure %.2f ms\n",
              1e3 * t_touch,
              1e3 * x_touch,
              1e3 * t_meet,
              1e3 * x_meet,
              n_met,
              n_left,
              n_right,
              1e3 * t_lo,
              1e3 * t_hi,
              1e3 * x_lo,
              1e3 * x_hi,
              1e3 * max_exposure);
  // Both fronts, each over the channel's height (8 rows).
  EXPECT_GE(n_left, 8u);
  EXPECT_GE(n_right, 8u);
  // Recorded once the fronts have closed the kernel support between them,
  // about 2h at the speed they approach, where they touched.
  const double h = 1.3 * dp, t_close = 2. * h / (v1 + v2);
  EXPECT_GE(t_lo, t_touch);
  EXPECT_LT(t_hi, t_touch + 2. * t_close);
  EXPECT_GT(x_lo, x_touch - 2. * h);
  EXPECT_LT(x_hi, x_touch + 2. * h);
  // The fronts' particles had been at the surface from the start.
  EXPECT_GT(max_exposure, 0.9 * t_touch);
}
