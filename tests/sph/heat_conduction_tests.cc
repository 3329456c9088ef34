// SPH conduction, seed eq. (24) (Cleary & Monaghan 1999): pair law,
// consistency on a lattice, slab series solution with convergence order,
// 2D square, composite wall with a conductivity ratio of 100.
#include "heat_test_scenes.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <limits>
#include <openmp_team.h>
#include <sphcast/sph/heat/heat_conduction_cleary1999.h>
#include <sphcast/sph/heat/thermal_solver.h>
#include <sphcast/sph/physics_module.h>
#include <vector>

using namespace sphcast::sph;
using namespace sphcast::sph::heat_test;

// constant_material, slab_settings and slab_error are in
// verification/heat_reference_scenes.h (shared with `sphcast bench`).



TEST(HeatConductionPairLaw, HarmonicMeanSeriesAndSymmetry)
{
  // Twice the harmonic mean, symmetric, zero when a side does not conduct.
  EXPECT_DOUBLE_EQ(pair_conductance_cleary1999(2., 2.), 4.);
  EXPECT_DOUBLE_EQ(pair_conductance_cleary1999(1., 100.), 400. / 101.);
  EXPECT_EQ(pair_conductance_cleary1999(0., 5.), 0.);
  EXPECT_EQ(pair_conductance_cleary1999(3.7, 0.19),
            pair_conductance_cleary1999(0.19, 3.7));
  const double inf = std::numeric_limits<double>::infinity();
  // Series law: perfect contact is eq. (24); a held partner is 4 k_i.
  EXPECT_DOUBLE_EQ(series_pair_conductance(1., 100., inf, 0.),
                   pair_conductance_cleary1999(1., 100.));
  EXPECT_DOUBLE_EQ(series_pair_conductance(90., inf, inf, 0.), 360.);
  // Resistance-dominated limit: K -> 2 h d_n.
  EXPECT_NEAR(series_pair_conductance(1e9, inf, 50., 1e-3) / (2. * 50. * 1e-3),
              1.,
              1e-9);
  EXPECT_EQ(series_pair_conductance(90., inf, 5000., 0.), 0.);
  // The pair heat rate is antisymmetric to the last bit.
  const double q_ij =
    pair_heat_rate(1e-6, 2e-6, 3.3, 612.1, 587.3, 1.1e-3, -7e9, 1.7e-8);
  const double q_ji =
    pair_heat_rate(2e-6, 1e-6, 3.3, 587.3, 612.1, 1.1e-3, -7e9, 1.7e-8);
  EXPECT_EQ(q_ij, -q_ji);
  EXPECT_LT(q_ij, 0.); // hot i loses heat
}



TEST(HeatConductionLattice, QuadraticFieldGivesLaplacian)
{
  // T = T0 + a x^2 + b y^2: dH/dt = k (2a + 2b)/rho in the interior, within
  // the lattice moment of the sum at h = 1.3 dp (0.02 %) plus round-off.
  Box<2>       box(0.05, 30, 2500.);
  HeatSettings s = slab_settings(400., 300.);
  s.wall.type    = ThermalWallType::adiabatic;
  ThermalSolver<2> solver(s, box.h);
  solver.initialise(box.particles);
  const double a = 2e4, b = -7e3;
  for (std::size_t i = 0; i < box.particles.n_particles(); ++i)
    {
      const auto &x = box.particles.position[i];
      solver.set_temperature(box.particles,
                             i,
                             400. + a * x[0] * x[0] + b * x[1] * x[1]);
    }
  // Conducting walls so that the walls carry the quadratic field too.
  solver.set_wall_type(1, ThermalWallType::conducting, 0.);
  solver.set_material(1, EnthalpyModel(s.melt));
  for (std::size_t i = 0; i < box.particles.n_particles(); ++i)
    {
      const auto &x = box.particles.position[i];
      solver.set_temperature(box.particles,
                             i,
                             400. + a * x[0] * x[0] + b * x[1] * x[1]);
    }
  solver.compute_rates(box.particles, box.cells);
  const double exact = 100. * (2. * a + 2. * b) / 2500.;
  double       worst = 0.;
  for (std::size_t i = 0; i < box.particles.n_particles(); ++i)
    if (box.particles.kind[i] == ParticleKind::fluid)
      worst =
        std::max(worst, std::abs(box.particles.enthalpy_rate[i] / exact - 1.));
  EXPECT_LT(worst, 2e-3);
}



TEST(HeatConductionSlab, StripMatchesSeriesWithinOnePercent)
{
  // Slab series (docs/model.md, Verification references), 40 particles
  // across, at alpha t/l^2 = 0.02 and 0.1.
  for (const double fo : {0.02, 0.1})
    {
      const auto [e_max, e_l2] = slab_error(40, fo);
      std::printf("slab n=40 Fo=%.2f: max error %.4e, L2 error %.4e\n",
                  fo,
                  e_max,
                  e_l2);
      EXPECT_LT(e_max, 0.01) << "Fo = " << fo;
    }
}



TEST(HeatConductionSlab, ConvergenceOrder)
{
  // First order is what the boundary treatment gives with h/dp fixed: the
  // wall pairs are exact in total flux for a linear profile but not
  // particle by particle in the 2h layer next to the wall (the interior sum
  // is second order). 20 particles across is still pre-asymptotic.
  std::vector<unsigned int> n = {40, 80, 160};
  std::vector<double>       e;
  for (const unsigned int k : n)
    {
      e.push_back(slab_error(k, 0.05).second);
      std::printf("slab Fo=0.05 n=%u: L2 error %.4e\n", k, e.back());
    }
  // Least-squares slope of log e against log dp.
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < n.size(); ++i)
    {
      const double x = std::log(1. / n[i]), y = std::log(e[i]);
      sx += x, sy += y, sxx += x * x, sxy += x * y;
    }
  const double order = (n.size() * sxy - sx * sy) / (n.size() * sxx - sx * sx);
  std::printf("slab convergence order %.3f\n", order);
  EXPECT_GT(order, 0.85);
  EXPECT_LT(e.back(), 1e-3);
}



TEST(HeatConductionSlab, SquareMatchesProductSeries)
{
  // 2D square, walls at T_w on all four sides: theta = theta(x) theta(y).
  const double     T0 = 400., T_w = 300., l = 0.1;
  Box<2>           box(l, 40, 2500.);
  ThermalSolver<2> solver(slab_settings(T0, T_w), box.h);
  solver.initialise(box.particles);
  const double alpha = 100. / (2500. * 1000.);
  run_to(solver, box.particles, box.cells, 0.03 * l * l / alpha);
  double e_max = 0.;
  for (std::size_t i = 0; i < box.particles.n_particles(); ++i)
    if (box.particles.kind[i] == ParticleKind::fluid)
      {
        const auto  &x     = box.particles.position[i];
        const double exact = slab_theta(x[0], solver.time(), alpha, l) *
                             slab_theta(x[1], solver.time(), alpha, l);
        e_max =
          std::max(e_max,
                   std::abs((box.particles.temperature[i] - T_w) / (T0 - T_w) -
                            exact));
      }
  std::printf("square n=40 Fo=0.03: max error %.4e\n", e_max);
  EXPECT_LT(e_max, 0.01);
}



TEST(HeatConductionCompositeWall, SteadyStateWithConductivityRatio100)
{
  // Two SPH materials, k1 = 1 and k2 = 100 W/mK, each half of the strip,
  // walls at 400 K (left) and 300 K (right). Same diffusivity on both
  // sides, so the transient dies at the same rate everywhere.
  const double L = 0.04, T_L = 400., T_R = 300., k1 = 1., k2 = 100.;
  Strip<2>     strip(L, 40, 2500., 8, 3, 0.5 * L, 2500.);
  HeatSettings s = slab_settings(T_L, T_L);
  s.melt         = constant_material(2500., k1, 1000.);
  ThermalSolver<2> solver(s, strip.h);
  solver.set_material(2, EnthalpyModel(constant_material(2500., k2, 1e5)));
  solver.initialise(strip.particles);
  auto &p = strip.particles;
  for (std::size_t i = 0; i < p.n_particles(); ++i)
    if (p.position[i][0] > L)
      solver.set_temperature(p, i, T_R);
  solver.restart_ledger(p);
  const double alpha = k1 / (2500. * 1000.);
  run_to(solver, p, strip.cells, 2. * L * L / alpha);

  // Exact: series resistances.
  const double q_exact = (T_L - T_R) / (0.5 * L / k1 + 0.5 * L / k2);
  const double T_int   = T_L - q_exact * 0.5 * L / k1;
  // Least-squares line through the particles of each material, away
  // from the interface and the walls (2h).
  auto fit = [&](const unsigned int mat, double &slope, double &offset) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0, n = 0;
    for (std::size_t i = 0; i < p.n_particles(); ++i)
      {
        const double x = p.position[i][0];
        if (p.kind[i] == ParticleKind::wall || p.material[i] != mat ||
            std::abs(x - 0.5 * L) < 2. * strip.h || x < 2. * strip.h ||
            x > L - 2. * strip.h)
          continue;
        sx += x, sy += p.temperature[i], sxx += x * x,
          sxy += x * p.temperature[i], n += 1;
      }
    slope  = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    offset = (sy - slope * sx) / n;
  };
  double s1, o1, s2, o2;
  fit(0, s1, o1);
  fit(2, s2, o2);
  const double q1 = -k1 * s1, q2 = -k2 * s2;
  const double T_int1 = o1 + s1 * 0.5 * L, T_int2 = o2 + s2 * 0.5 * L;
  std::printf("composite: q1/q = %.5f, q2/q = %.5f, interface T %.4f / %.4f "
              "(exact %.4f), wall heat rate %.3e W/m\n",
              q1 / q_exact,
              q2 / q_exact,
              T_int1,
              T_int2,
              T_int,
              solver.wall_heat_rate());
  EXPECT_NEAR(q1 / q_exact, 1., 0.01);
  EXPECT_NEAR(q2 / q_exact, 1., 0.01);
  EXPECT_NEAR((T_int1 - T_int) / (T_L - T_R), 0., 0.01);
  EXPECT_NEAR((T_int2 - T_int) / (T_L - T_R), 0., 0.01);
  // Steady: what enters on the left leaves on the right.
  EXPECT_LT(std::abs(solver.wall_heat_rate()) / (q_exact * 8 * strip.dp), 1e-3);
}



TEST(HeatConductionCoupledWalls, HandsOverEveryFluidWallPairOnce)
{
  // Walls a coupling evaluates (the FEM mould): the conduction pass takes
  // no heat across them (fluid rates bitwise those of adiabatic walls) and
  // hands over each fluid-wall pair within the support exactly once, the
  // same list with one or two threads; frozen melt is left to the coupling.
  // 4 900 particles: enough for the pass to split over two threads.
  Box<2>       box(0.05, 64, 2500.);
  HeatSettings s = slab_settings(700., 300.);
  s.wall.type    = ThermalWallType::adiabatic;
  auto &p        = box.particles;
  // One fluid particle beside the wall is frozen melt.
  std::size_t frozen = 0;
  while (!(p.kind[frozen] == ParticleKind::fluid &&
           p.position[frozen][0] < box.dp &&
           p.position[frozen][1] > 0.3 * box.length))
    ++frozen;
  p.kind[frozen]      = ParticleKind::frozen;
  const auto group_of = [&](const std::size_t i) {
    return p.kind[i] == ParticleKind::fluid ? fluid_cell_group :
                                              boundary_cell_group;
  };
  box.cells.build(p.position, 2. * box.h, 2, group_of);

  const auto rates_with = [&](const ThermalWallType type,
                              const unsigned int    threads) {
    ThermalSolver<2> solver(s, box.h);
    solver.set_n_threads(threads);
    solver.initialise(p);
    solver.set_wall_type(1, type, 0.);
    for (std::size_t i = 0; i < p.n_particles(); ++i)
      solver.set_temperature(p, i, 600. + 4e3 * p.position[i][0]);
    solver.compute_rates(p, box.cells);
    return std::make_pair(p.enthalpy_rate, solver.last_coupled_pairs());
  };
  const auto [adiabatic_rate, no_pairs] =
    rates_with(ThermalWallType::adiabatic, 1);
  const auto [coupled_rate, pairs] = rates_with(ThermalWallType::coupled, 1);
  EXPECT_TRUE(no_pairs.empty());
  EXPECT_EQ(coupled_rate, adiabatic_rate);

  // Every fluid-wall pair closer than 2h, by brute force.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> expected, found;
  for (std::uint32_t i = 0; i < p.n_particles(); ++i)
    for (std::uint32_t j = 0; j < p.n_particles(); ++j)
      if (p.kind[i] == ParticleKind::fluid && p.kind[j] == ParticleKind::wall &&
          norm(p.position[i] - p.position[j]) < 2. * box.h)
        expected.emplace_back(i, j);
  for (const auto &pair : pairs)
    {
      found.emplace_back(pair.melt, pair.wall);
      EXPECT_DOUBLE_EQ(pair.distance,
                       norm(p.position[pair.melt] - p.position[pair.wall]));
      EXPECT_LT(norm(pair.r - (p.position[pair.melt] - p.position[pair.wall])),
                1e-15);
    }
  ASSERT_GT(expected.size(), 500u);
  std::sort(found.begin(), found.end());
  EXPECT_EQ(found, expected);

  // The list does not depend on the thread count.
  const auto [rate_2, pairs_2] = rates_with(ThermalWallType::coupled, 2);
  ASSERT_EQ(pairs_2.size(), pairs.size());
  for (std::size_t k = 0; k < pairs.size(); ++k)
    EXPECT_TRUE(pairs_2[k].melt == pairs[k].melt &&
                pairs_2[k].wall == pairs[k].wall);

  // Fluid and walls in one group: the pass would miss the pairs whose wall
  // comes first, so it refuses.
  box.cells.build(p.position, 2. * box.h);
  EXPECT_THROW(rates_with(ThermalWallType::coupled, 1), std::logic_error);
}



// The conduction pass on two threads (each thread its own accumulator,
// chunks of the cell order dealt in turn) gives the rates of one thread to
// round-off, and conserves energy as exactly: a box of melt in conducting
// walls, the melt first in the cell order as in a run (group 0), with a
// temperature field that varies on the scale of a few particles.
TEST(HeatConductionThreads, TwoThreadsGiveTheRatesOfOne)
{
  const int team = sphcast::testing::openmp_team_of(2);
  if (team != 2)
    GTEST_SKIP() << "OpenMP gives " << team << " thread(s) here";
  Box<2>       box(0.05, 90, 2500.);
  HeatSettings s = slab_settings(400., 300.);
  s.wall.type    = ThermalWallType::adiabatic;
  auto &p        = box.particles;
  box.cells.build(
    p.position,
    2. * box.h,
    2,
    [&](const std::size_t i) {
      return p.kind[i] == ParticleKind::fluid ? 0 : 1;
    },
    1);
  std::vector<double> rates[2];
  for (const unsigned int n_threads : {1u, 2u})
    {
      ThermalSolver<2> solver(s, box.h);
      solver.set_n_threads(n_threads);
      solver.set_wall_type(1, ThermalWallType::conducting, 0.);
      solver.set_material(1, EnthalpyModel(s.melt));
      solver.initialise(p);
      for (std::size_t i = 0; i < p.n_particles(); ++i)
        {
          const auto &x = p.position[i];
          solver.set_temperature(
            p, i, 400. + 50. * std::sin(300. * x[0]) * std::cos(170. * x[1]));
        }
      solver.compute_rates(p, box.cells);
      rates[n_threads - 1] = p.enthalpy_rate;
    }
  ASSERT_GT(p.n_particles(), 2u * 2048u); // a team of two
  double scale = 0., worst = 0., net[2] = {0., 0.}, gross = 0.;
  for (std::size_t i = 0; i < p.n_particles(); ++i)
    {
      scale = std::max(scale, std::abs(rates[0][i]));
      worst = std::max(worst, std::abs(rates[1][i] - rates[0][i]));
      for (int t = 0; t < 2; ++t)
        net[t] += p.mass[i] * rates[t][i];
      gross += p.mass[i] * std::abs(rates[0][i]);
    }
  ASSERT_GT(scale, 0.);
  EXPECT_LT(worst, 1e-12 * scale);
  // Adiabatic box, conducting walls included: the heat only moves.
  EXPECT_LT(std::abs(net[0]), 1e-12 * gross);
  EXPECT_LT(std::abs(net[1]), 1e-12 * gross);
}
