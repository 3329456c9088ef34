// Poiseuille and Couette start-up (Morris, Fox & Zhu 1997) against the
// series solutions of docs/model.md (Verification references), periodic
// along the flow. The scenes live in verification/flow_reference_scenes.h
// (shared with `sphcast bench`).
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <sphcast/sph/simulation.h>
#include <sphcast/verification/flow_reference_scenes.h>

using namespace sphcast::sph;

namespace
{
  using reference::channel_l2_error;
  using reference::channel_scene;

  template <int dim>
  void
  check_start_up(Simulation<dim>           &sim,
                 const bool                 couette,
                 const std::vector<double> &times,
                 const double               tol)
  {
    for (const double t_check : times)
      {
        while (sim.time() < t_check)
          sim.step();
        const double e = channel_l2_error(sim, couette);
        EXPECT_LT(e, tol) << "t = " << sim.time();
        std::printf("  L2 error at t = %.3f s: %.4f\n", sim.time(), e);
      }
  }
} // namespace

TEST(FlowChannel, Poiseuille2DCleary)
{
  Simulation<2> sim(channel_scene(2, 20, false));
  EXPECT_DOUBLE_EQ(sim.cleary_xi(), 4.6);
  check_start_up(sim, false, {0.05, 0.1, 0.2, 1.0}, 0.02);
}

TEST(FlowChannel, Poiseuille2DMorris)
{
  auto s      = channel_scene(2, 20, false);
  s.viscosity = ViscosityModel::morris1997;
  Simulation<2> sim(s);
  check_start_up(sim, false, {0.05, 0.1, 0.2, 1.0}, 0.02);
}

// The Taylor-consistent xi = d + 2 leaves the channel ~15 % too fast: the
// test pins down that the effective value matters (and that the error
// measure can fail).
TEST(FlowChannel, Poiseuille2DConsistentXiIsTooFast)
{
  auto s      = channel_scene(2, 20, false);
  s.cleary_xi = 4.;
  Simulation<2> sim(s);
  while (sim.time() < 1.0)
    sim.step();
  EXPECT_GT(channel_l2_error(sim, false), 0.1);
}

TEST(FlowChannel, Couette2D)
{
  Simulation<2> sim(channel_scene(2, 20, true));
  check_start_up(sim, true, {0.05, 0.1, 0.2, 0.6}, 0.02);
}

TEST(FlowChannel, Poiseuille3DCleary)
{
  Simulation<3> sim(channel_scene(3, 12, false));
  EXPECT_DOUBLE_EQ(sim.cleary_xi(), 5.6);
  check_start_up(sim, false, {0.1, 0.2, 0.5}, 0.02);
}

TEST(FlowChannel, Couette3D)
{
  Simulation<3> sim(channel_scene(3, 12, true));
  check_start_up(sim, true, {0.1, 0.3}, 0.02);
}

// Free-slip walls (Flow/Slip = FreeSlip) take no shear: the body-forced
// channel accelerates as a plug, u_x = F t at every particle, where the
// no-slip channel's walls hold it back (Poiseuille start-up).
TEST(FlowChannel, FreeSlipChannelAcceleratesAsAPlug2D)
{
  for (const auto slip : {SlipCondition::free_slip, SlipCondition::no_slip})
    {
      SceneSettings s = channel_scene(2, 20, false);
      s.slip          = slip;
      Simulation<2> sim(s);
      while (sim.time() < 0.05)
        sim.step();
      const auto  &p     = sim.particles();
      const double plug  = reference::channel_force * sim.time();
      double       worst = 0.;
      for (std::size_t i = 0; i < p.n_particles(); ++i)
        if (p.kind[i] == ParticleKind::fluid)
          worst = std::max(worst, std::abs(p.velocity[i][0] / plug - 1.));
      std::printf("  %s: largest |u_x / (F t) - 1| %.4f at t = %.3f s\n",
                  slip == SlipCondition::free_slip ? "free slip" : "no slip",
                  worst,
                  sim.time());
      if (slip == SlipCondition::free_slip)
        EXPECT_LT(worst, 0.01);
      else
        EXPECT_GT(worst, 0.2);
    }
}
