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

namespace
{
  /// The lever rule of reference::mushy_melt_settings() (solidus 500 K,
  /// liquidus 600 K, solvent 700 K): f_s = 2 (600 - T)/(700 - T).
  double
  lever_rule(const double T)
  {
    return 2. * (600. - T) / (700. - T);
  }

  /// What one front's meetings recorded: how many particles, and the range
  /// of their meeting times [s], places x [m], temperatures [K] and solid
  /// fractions.
  struct FrontRecord
  {
    std::size_t n    = 0;
    double      t_lo = 1e9, t_hi = 0., x_lo = 1e9, x_hi = 0.;
    double      T_lo = 1e9, T_hi = 0., fs_lo = 1e9, fs_hi = 0.;
    std::size_t n_facing = 0; ///< of them, whose normal faced the other block

    void
    add(const FreeSurfaceHistory<2>::Record &r, const double facing_x)
    {
      ++n;
      t_lo  = std::min(t_lo, r.meeting_time);
      t_hi  = std::max(t_hi, r.meeting_time);
      x_lo  = std::min(x_lo, r.meeting_position[0]);
      x_hi  = std::max(x_hi, r.meeting_position[0]);
      T_lo  = std::min(T_lo, r.meeting_temperature);
      T_hi  = std::max(T_hi, r.meeting_temperature);
      fs_lo = std::min(fs_lo, r.meeting_solid_fraction);
      fs_hi = std::max(fs_hi, r.meeting_solid_fraction);
      n_facing += r.normal[0] * facing_x > 0.;
      // Each record's pair (T, f_s) is one state of the lever rule.
      EXPECT_NEAR(r.meeting_solid_fraction,
                  lever_rule(r.meeting_temperature),
                  1e-9);
    }

    void
    print(const char *name) const
    {
      std::printf("  %s front: %zu met (%zu facing) at %.2f-%.2f ms, x = "
                  "%.2f-%.2f mm, %.3f-%.3f K, f_s %.4f-%.4f\n",
                  name,
                  n,
                  n_facing,
                  1e3 * t_lo,
                  1e3 * t_hi,
                  1e3 * x_lo,
                  1e3 * x_hi,
                  T_lo,
                  T_hi,
                  fs_lo,
                  fs_hi);
    }
  };

  /// Two colliding fronts: where and when they touched, measured directly,
  /// and what each front's meetings recorded.
  struct Collision
  {
    double      t_touch = std::nan(""), x_touch = std::nan("");
    FrontRecord left, right;
    double      max_exposure = 0.;
  };

  /// Two blocks of mushy melt, the left at @p T_left, the right at
  /// @p T_right [K], pushed at each other by pistons along a 4 mm channel
  /// without gravity, the left at @p v1, the right at @p v2 [m/s], run
  /// until the fronts have met.
  Collision
  collide(const double T_left,
          const double T_right,
          const double v1 = 0.6,
          const double v2 = 0.3)
  {
    const double  L = 0.06, Hc = 0.004, c0 = 20.;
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
    auto          heat =
      std::make_shared<HeatPhysicsModule<2>>(reference::mushy_melt_settings(
        1000., 1e-3, T_left, MushyViscosityModel::none));
    sim.add_module(heat);

    // Which block each particle came from, and the right block's
    // temperature.
    auto             &p0 = sim.particles();
    std::vector<char> left(p0.n_particles(), 0);
    for (std::size_t i = 0; i < p0.n_particles(); ++i)
      {
        left[p0.id[i]] = p0.position[i][0] < 0.03;
        if (p0.kind[i] == ParticleKind::fluid && !left[p0.id[i]])
          heat->solver().set_temperature(p0, i, T_right);
      }
    heat->solver().restart_ledger(p0);

    // Where and when the fronts touch, measured directly: the first step at
    // which a particle of one block comes within dp of one of the other.
    Collision    c;
    const double t_meet = 0.02 / (v1 + v2);
    while (sim.time() < t_meet + 0.04 / c0)
      {
        sim.step();
        const auto &q = sim.particles();
        if (!std::isnan(c.t_touch))
          continue;
        for (std::size_t i = 0; i < q.n_particles(); ++i)
          for (std::size_t j = 0; j < q.n_particles(); ++j)
            if (q.kind[i] == ParticleKind::fluid &&
                q.kind[j] == ParticleKind::fluid && left[q.id[i]] &&
                !left[q.id[j]] && norm(q.position[i] - q.position[j]) < dp &&
                std::isnan(c.t_touch))
              {
                c.t_touch = sim.time();
                c.x_touch = 0.5 * (q.position[i][0] + q.position[j][0]);
              }
      }
    const FreeSurfaceHistory<2> &history = *sim.free_surface_history();
    const auto                  &p       = sim.particles();
    for (std::size_t i = 0; i < p.n_particles(); ++i)
      {
        if (p.kind[i] != ParticleKind::fluid)
          continue;
        const auto &r = history.record(p.id[i]);
        if (std::isnan(r.meeting_time))
          continue;
        // The left front faces +x, the right one -x.
        if (left[p.id[i]])
          c.left.add(r, 1.);
        else
          c.right.add(r, -1.);
        c.max_exposure = std::max(c.max_exposure, r.exposure);
      }
    std::printf("two fronts at %.0f K and %.0f K: touched at %.2f ms, x = "
                "%.2f mm (at the pistons' speeds: %.2f ms, %.2f mm); largest "
                "exposure %.2f ms\n",
                T_left,
                T_right,
                1e3 * c.t_touch,
                1e3 * c.x_touch,
                1e3 * t_meet,
                1e3 * (0.02 + v1 * t_meet),
                1e3 * c.max_exposure);
    c.left.print("left");
    c.right.print("right");
    return c;
  }
} // namespace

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
  const double    T0 = 580.;
  const Collision c  = collide(T0, T0);
  for (const FrontRecord *f : {&c.left, &c.right})
    {
      // Each front over the channel's height (8 rows), its 6 inner rows
      // facing the other (the rows along the channel's walls, whose support
      // the walls fill, have a normal that may point anywhere).
      EXPECT_GE(f->n, 8u);
      EXPECT_GE(f->n_facing, 6u);
      // Recorded once the fronts have closed the kernel support between
      // them, about 2h at the speed they approach, where they touched.
      const double h = 1.3 * dp, t_close = 2. * h / (0.6 + 0.3);
      EXPECT_GE(f->t_lo, c.t_touch);
      EXPECT_LT(f->t_hi, c.t_touch + 2. * t_close);
      EXPECT_GT(f->x_lo, c.x_touch - 2. * h);
      EXPECT_LT(f->x_hi, c.x_touch + 2. * h);
      // One temperature: nothing flows between them.
      EXPECT_NEAR(f->T_lo, T0, 1e-9);
      EXPECT_NEAR(f->T_hi, T0, 1e-9);
      EXPECT_NEAR(f->fs_lo, 1. / 3., 1e-9);
      EXPECT_NEAR(f->fs_hi, 1. / 3., 1e-9);
    }
  // The fronts' particles had been at the surface from the start.
  EXPECT_GT(c.max_exposure, 0.9 * c.t_touch);
}

// A cold shut is where a front that has cooled on its way meets another:
// the indicator must keep each front's own state at the meeting, so that
// the colder front is the one a user finds. The same collision with the
// left block at 590 K (f_s = 0.18) and the right at 540 K (f_s = 0.75).
// Heat flows between the fronts once they are within 2h, about 2 ms before
// the meeting is recorded; across k = 1 W/(m K) and 50 K that moves a front
// particle's temperature by about k dT t/(rho c dp^2) = 0.4 K, less in the
// mushy zone (its latent heat): each front must keep its own temperature
// within 1 K, and each record's solid fraction must be the lever rule's at
// its temperature (FrontRecord::add). The temperatures change too little
// here to tell the state at the meeting from that at the end of the run;
// the meeting's time and place are the other test's.
TEST(FreeSurfaceHistory, ColderFrontKeepsItsStateAtTheMeeting)
{
  const double    T_warm = 590., T_cold = 540.;
  const Collision c = collide(T_warm, T_cold);
  EXPECT_GE(c.left.n, 8u);
  EXPECT_GE(c.right.n, 8u);
  EXPECT_GT(c.left.T_lo, T_warm - 1.);
  EXPECT_LT(c.left.T_hi, T_warm + 1e-9);
  EXPECT_GT(c.right.T_lo, T_cold - 1e-9);
  EXPECT_LT(c.right.T_hi, T_cold + 1.);
}
