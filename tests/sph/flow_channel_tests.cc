// Poiseuille and Couette start-up (Morris, Fox & Zhu 1997) against the
// series solutions of DESIGN.md §3, periodic along the flow.
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <sphcast/sph/simulation.h>

using namespace sphcast::sph;

namespace
{
  constexpr double pi = 3.14159265358979323846;
  constexpr double L = 1e-3, nu = 1e-6, F = 1e-4, V0 = 1.25e-5;

  double
  poiseuille(const double y, const double t)
  {
    double v = F / (2 * nu) * y * (L - y);
    for (int k = 0; k < 200; ++k)
      {
        const int m = 2 * k + 1;
        v -= 4 * F * L * L / (nu * pi * pi * pi * m * m * m) *
             std::sin(m * pi * y / L) *
             std::exp(-m * m * pi * pi * nu * t / (L * L));
      }
    return v;
  }

  double
  couette(const double y, const double t)
  {
    double v = V0 * y / L;
    for (int n = 1; n < 400; ++n)
      v += 2 * V0 * (n % 2 ? -1. : 1.) / (n * pi) * std::sin(n * pi * y / L) *
           std::exp(-n * n * pi * pi * nu * t / (L * L));
    return v;
  }

  template <int dim>
  SceneSettings
  channel(const int n, const bool moving_lid)
  {
    const double  dp = L / n;
    const double  Lx = (dim == 2 ? 10 : 8) * dp;
    SceneSettings s;
    s.dimension        = dim;
    s.particle_spacing = dp;
    s.materials[0]     = FluidMaterial{1000., 1000. * nu};
    const Point3 lo{0, 0, 0}, hi{Lx, L, Lx};
    s.domain   = Box{lo, hi};
    s.periodic = {true, false, dim == 3};
    s.solid_boxes.push_back(Box{{0, -1, 0}, {Lx, 0, Lx}});
    s.fluid_blocks.push_back({Box{lo, hi}, 0, {}});
    // c0^2 >> F L / 1% and nu V/(L 1%) (Morris et al. 1997, sec. 3.3).
    s.sound_speed = 2e-2;
    if (moving_lid)
      {
        s.gravity = {0, 0, 0};
        s.pistons.push_back(
          Piston{Box{{0, L, 0}, {Lx, 1, Lx}}, {1, 0, 0}, {{0., V0}}});
      }
    else
      {
        s.gravity = {F, 0, 0};
        s.solid_boxes.push_back(Box{{0, L, 0}, {Lx, 1, Lx}});
      }
    return s;
  }

  /// Relative L2 error of u_x over the fluid particles.
  template <int dim, class Exact>
  double
  l2_error(const Simulation<dim> &sim, Exact exact)
  {
    const auto &p  = sim.particles();
    double      e2 = 0., r2 = 0.;
    for (std::size_t i = 0; i < p.n_particles(); ++i)
      if (p.kind[i] == ParticleKind::fluid)
        {
          const double ve = exact(p.position[i][1], sim.time());
          e2 += std::pow(p.velocity[i][0] - ve, 2);
          r2 += ve * ve;
        }
    return std::sqrt(e2 / r2);
  }

  template <int dim, class Exact>
  void
  check_start_up(Simulation<dim>           &sim,
                 Exact                      exact,
                 const std::vector<double> &times,
                 const double               tol)
  {
    for (const double t_check : times)
      {
        while (sim.time() < t_check)
          sim.step();
        const double e = l2_error(sim, exact);
        EXPECT_LT(e, tol) << "t = " << sim.time();
        std::printf("  L2 error at t = %.3f s: %.4f\n", sim.time(), e);
      }
  }
} // namespace

TEST(FlowChannel, Poiseuille2DCleary)
{
  Simulation<2> sim(channel<2>(20, false));
  EXPECT_DOUBLE_EQ(sim.cleary_xi(), 4.6);
  check_start_up(sim, poiseuille, {0.05, 0.1, 0.2, 1.0}, 0.02);
}

TEST(FlowChannel, Poiseuille2DMorris)
{
  auto s      = channel<2>(20, false);
  s.viscosity = ViscosityModel::morris1997;
  Simulation<2> sim(s);
  check_start_up(sim, poiseuille, {0.05, 0.1, 0.2, 1.0}, 0.02);
}

// The Taylor-consistent xi = d + 2 leaves the channel ~15 % too fast: the
// test pins down that the effective value matters (and that the error
// measure can fail).
TEST(FlowChannel, Poiseuille2DConsistentXiIsTooFast)
{
  auto s      = channel<2>(20, false);
  s.cleary_xi = 4.;
  Simulation<2> sim(s);
  while (sim.time() < 1.0)
    sim.step();
  EXPECT_GT(l2_error(sim, poiseuille), 0.1);
}

TEST(FlowChannel, Couette2D)
{
  Simulation<2> sim(channel<2>(20, true));
  check_start_up(sim, couette, {0.05, 0.1, 0.2, 0.6}, 0.02);
}

TEST(FlowChannel, Poiseuille3DCleary)
{
  Simulation<3> sim(channel<3>(12, false));
  EXPECT_DOUBLE_EQ(sim.cleary_xi(), 5.6);
  check_start_up(sim, poiseuille, {0.1, 0.2, 0.5}, 0.02);
}

TEST(FlowChannel, Couette3D)
{
  Simulation<3> sim(channel<3>(12, true));
  check_start_up(sim, couette, {0.1, 0.3}, 0.02);
}
