// The variable smoothing length of seed eq. 20 (SceneSettings::
// variable_smoothing_length): h_i from the density, symmetric pairs, and
// the flow scenes that must still hold with it.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <gtest/gtest.h>
#include <random>
#include <sphcast/sph/simulation.h>
#include <sphcast/verification/flow_reference_scenes.h>
#include <utility>
#include <vector>

using namespace sphcast::sph;

namespace
{
  SceneSettings
  periodic_box(const int dim)
  {
    SceneSettings s             = reference::periodic_melt_box(dim);
    s.variable_smoothing_length = true;
    return s;
  }

  /**
   * Densities spread +-5 % and velocities of 0.2 m/s at random over the
   * periodic box, 200 steps: returns the largest |sum m v - P0| over the
   * run divided by sum m |v| at the start [-], and the largest spread of
   * h_i (max/min) over the run [-].
   */
  template <int dim>
  void
  stir(Simulation<dim> &sim)
  {
    auto                                  &p = sim.particles();
    std::mt19937                           gen(7);
    std::uniform_real_distribution<double> u(-1., 1.);
    for (std::size_t i = 0; i < p.n_particles(); ++i)
      {
        p.density[i] *= 1. + 0.05 * u(gen);
        for (int d = 0; d < dim; ++d)
          p.velocity[i][d] = 0.2 * u(gen);
      }
  }

  template <int dim>
  std::pair<double, double>
  momentum_drift()
  {
    Simulation<dim> sim(periodic_box(dim));
    auto           &p = sim.particles();
    stir(sim);
    auto momentum = [&]() {
      Vec<dim> P;
      for (std::size_t i = 0; i < p.n_particles(); ++i)
        P += p.mass[i] * p.velocity[i];
      return P;
    };
    double scale = 0.;
    for (std::size_t i = 0; i < p.n_particles(); ++i)
      scale += p.mass[i] * norm(p.velocity[i]);
    const Vec<dim> P0     = momentum();
    double         drift  = 0.;
    double         spread = 1.;
    for (int k = 0; k < 200; ++k)
      {
        sim.step();
        drift         = std::max(drift, norm(momentum() - P0) / scale);
        const auto &h = sim.smoothing_lengths();
        EXPECT_EQ(h.size(), p.n_particles());
        const auto [lo, hi] = std::minmax_element(h.begin(), h.end());
        spread              = std::max(spread, *hi / *lo);
      }
    return {drift, spread};
  }
} // namespace

// Seed eq. 20 per particle: a melt at rho = 1.1 rho0 has h = h0 1.1^(-1/d);
// at fixed h the per-particle array stays empty (no cost).
TEST(FlowVariableSmoothing, SmoothingLengthFollowsTheDensity)
{
  for (const int dim : {2, 3})
    {
      double worst = 0.;
      auto   check = [&](auto &sim) {
        auto &p = sim.particles();
        for (std::size_t i = 0; i < p.n_particles(); ++i)
          p.density[i] = 1.1 * 1000.;
        sim.step();
        const auto  &h  = sim.smoothing_lengths();
        const double h0 = sim.smoothing_length();
        ASSERT_EQ(h.size(), p.n_particles());
        // h is taken at the step's neighbour search, before its density
        // update; the melt is at rest, so the density has not moved.
        for (std::size_t i = 0; i < p.n_particles(); ++i)
          worst =
            std::max(worst,
                     std::abs(h[i] / (h0 * std::pow(1.1, -1. / dim)) - 1.));
      };
      if (dim == 2)
        {
          Simulation<2> sim(periodic_box(2));
          check(sim);
        }
      else
        {
          Simulation<3> sim(periodic_box(3));
          check(sim);
        }
      std::printf("  %dD: largest |h / (h0 1.1^(-1/d)) - 1| %.2e\n",
                  dim,
                  worst);
      EXPECT_LT(worst, 1e-12);
    }
  SceneSettings fixed             = periodic_box(2);
  fixed.variable_smoothing_length = false;
  Simulation<2> sim(fixed);
  sim.step();
  EXPECT_TRUE(sim.smoothing_lengths().empty());
}

// Each pair's force is added to both particles with opposite signs, so the
// total momentum of a periodic box is conserved to round-off while h_i
// spreads by 3-5 %.
TEST(FlowVariableSmoothing, MomentumConservedInAPeriodicBox)
{
  const auto [drift2, spread2] = momentum_drift<2>();
  const auto [drift3, spread3] = momentum_drift<3>();
  std::printf("  momentum drift / sum m|v|: 2D %.2e (h spread %.4f), 3D "
              "%.2e (%.4f)\n",
              drift2,
              spread2,
              drift3,
              spread3);
  EXPECT_LT(drift2, 1e-12);
  EXPECT_LT(drift3, 1e-12);
  EXPECT_GT(spread2, 1.01);
  EXPECT_GT(spread3, 1.01);
}

// The pair kernel must be a symmetric function of the pair (h_ij = (h_i +
// h_j)/2): the symmetric loops evaluate each pair once, from whichever
// particle comes first in the cell order, so a kernel at h_i alone would make
// the result depend on the particles' numbering. The stirred box, 10 steps,
// numbered as built and in reverse (no reordering by cell): the same
// densities, up to round-off.
TEST(FlowVariableSmoothing, PairKernelIsSymmetric)
{
  std::vector<double> rho[2];
  for (const int reversed : {0, 1})
    {
      SceneSettings s    = periodic_box(2);
      s.reorder_interval = 0;
      Simulation<2> sim(s);
      stir(sim);
      auto &p = sim.particles();
      if (reversed)
        {
          std::vector<std::uint32_t> order(p.n_particles());
          for (std::size_t i = 0; i < order.size(); ++i)
            order[i] = std::uint32_t(order.size() - 1 - i);
          p.renumber(order);
        }
      for (int k = 0; k < 10; ++k)
        sim.step();
      rho[reversed] = p.density;
      std::sort(rho[reversed].begin(), rho[reversed].end());
    }
  double worst = 0.;
  for (std::size_t i = 0; i < rho[0].size(); ++i)
    worst = std::max(worst, std::abs(rho[0][i] / rho[1][i] - 1.));
  std::printf("  largest density difference between two numberings %.2e\n",
              worst);
  EXPECT_LT(worst, 1e-12);
}

// The hydrostatic column with eq. 20 is FlowScene.HydrostaticColumn2D-
// VariableSmoothingLength (the shared check of tests/sph/flow_scene_tests.cc).

// The closed-tank dam break with eq. 20: the energy may still only fall
// (the h_ij pair form is not exactly energy-conserving; the limit is
// FlowScene.ClosedTankEnergyNeverGrows').
TEST(FlowVariableSmoothing, ClosedTankEnergyNeverGrows)
{
  const auto f = reference::closed_tank_energy(20,
                                               0.4,
                                               WallContactForce::monaghan1994,
                                               true);
  std::printf("  variable h: max energy growth %.3e of E0, max KE %.3f E0, "
              "leaks %zu\n",
              f.max_growth,
              f.max_kinetic,
              f.max_leaked);
  EXPECT_LT(f.max_growth, 1e-3);
  EXPECT_GT(f.max_kinetic, 0.05);
  EXPECT_EQ(f.max_leaked, 0u);
}
