// The lumped (nodal Gauss-Lobatto) heat-capacity matrix: no undershoot
// next to a sudden surface load on coarse Q1 cells, ARKODE's diagonal
// mass, and the direct per-step stored-energy change. (The space order of a
// transient with either mass matrix: mould_accuracy_test.cc.)
#include "mould_test_cases.h"

#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <limits>
#include <numeric>
#include <sphcast/fem/mould_solver.h>

using namespace sphcast::fem;
using namespace sphcast::fem::testing;

namespace
{

  /// The tiny coupled die of tests/app/run_cases_tests.cc: H13 at 200 °C,
  /// 50 x 30 mm, 2 mm cells, a 30 x 20 mm cavity open at the top.
  MouldSettings
  coarse_die(const unsigned int degree, const MassMatrix mass)
  {
    MouldSettings s       = block(2,
                            {{0.05, 0.03, 0.}},
                            {{25, 15, 1}},
                            mould_material_library().at("h13_steel"));
    s.cavity_lower        = {{0.01, 0.01, 0.}};
    s.cavity_upper        = {{0.04, 0.03, 0.}};
    s.fe_degree           = degree;
    s.mass_matrix         = mass;
    s.initial_temperature = 473.15;
    s.nonlinear_tolerance = 1e-10;
    s.linear_tolerance    = 1e-13;
    return s;
  }

  /// Lowest temperature [K] at the vertices of the 1 mm lattice in the
  /// mould (every vertex of the 2 mm cells and every edge mid-point) after
  /// one step of 10 ms in which the cavity floor receives the heat of a
  /// 700 °C melt through h = 5000 W/(m^2 K), 2.5e6 W/m^2, all at once.
  double
  lowest_after_sudden_load(const unsigned int degree, const MassMatrix mass)
  {
    MouldSolver<2> solver(coarse_die(degree, mass), MPI_COMM_SELF);
    std::vector<std::array<double, 2>> lattice;
    for (unsigned int i = 0; i <= 50; ++i)
      for (unsigned int j = 0; j <= 30; ++j)
        {
          const double x = 1e-3 * i, y = 1e-3 * j;
          if (!(x > 0.01 + 1e-9 && x < 0.04 - 1e-9 && y > 0.01 + 1e-9))
            lattice.push_back({{x, y}});
        }
    solver.set_sample_points(lattice);
    const double        dt = 0.01;
    const auto         &p  = solver.interface_points();
    const auto         &w  = solver.interface_weights();
    std::vector<double> heat(p.size(), 0.);
    for (std::size_t q = 0; q < p.size(); ++q)
      if (std::abs(p[q][1] - 0.01) < 1e-12)
        heat[q] = 2.5e6 * w[q] * dt;
    solver.set_interface_heat(heat);
    solver.advance(dt);
    const auto T = solver.sample_temperatures();
    return *std::min_element(T.begin(), T.end());
  }

} // namespace



TEST(MouldLumping, SuddenSurfaceLoadDoesNotUndershootQ1)
{
  // Lumped Q1 with backward Euler is an M-matrix scheme on these square
  // cells: a heat load cannot lower any temperature. The consistent matrix
  // lowers the nodes next to the loaded ones (reported, not asserted).
  const double T0         = 473.15;
  const double lumped     = lowest_after_sudden_load(1, MassMatrix::lumped);
  const double consistent = lowest_after_sudden_load(1, MassMatrix::consistent);
  const double lumped2    = lowest_after_sudden_load(2, MassMatrix::lumped);
  const double consistent2 =
    lowest_after_sudden_load(2, MassMatrix::consistent);
  std::cout << "sudden load, lowest temperature change [K]: Q1 lumped "
            << lumped - T0 << ", Q1 consistent " << consistent - T0
            << "; Q2 lumped " << lumped2 - T0 << ", Q2 consistent "
            << consistent2 - T0 << std::endl;
  EXPECT_GE(lumped, T0 - 1e-9);
  EXPECT_LT(consistent, T0 - 1e-3);
}



TEST(MouldLumping, LumpedArkodeMatchesLumpedTheta)
{
  // The same lumped semi-discrete system, integrated by ARKODE (diagonal
  // mass, solve_mass a division) and by Crank-Nicolson with small steps.
  std::vector<double> T[2];
  for (const TimeScheme scheme : {TimeScheme::theta, TimeScheme::arkode})
    {
      MouldSettings s             = block(2,
                              {{0.04, 0.02, 0.}},
                              {{8, 4, 1}},
                              constant_material("steel", 7800., 25., 460.));
      s.fe_degree                 = 2;
      s.time_scheme               = scheme;
      s.theta                     = 0.5;
      s.linear_tolerance          = 1e-14;
      s.arkode_relative_tolerance = 1e-9;
      s.arkode_absolute_tolerance = 1e-7;
      s.boundaries                = {
                       condition({"left"}, BoundaryType::heat_flux, 0., 0., 1e6)};
      s.probes = {{"surface", {{0., 0.01, 0.}}},
                  {"inside", {{0.005, 0.01, 0.}}}};
      MouldSolver<2> solver(s, MPI_COMM_SELF);
      const double   dt = scheme == TimeScheme::theta ? 1e-3 : 0.1;
      for (unsigned int i = 0; i < std::lround(1. / dt); ++i)
        solver.advance(dt);
      T[scheme == TimeScheme::arkode] = solver.probe_temperatures();
    }
  std::cout << "lumped Q2, 1 s of 1 MW/m^2: CN " << T[0][0] << ", " << T[0][1]
            << " K; ARKODE " << T[1][0] << ", " << T[1][1] << " K" << std::endl;
  for (unsigned int i = 0; i < 2; ++i)
    EXPECT_NEAR(T[1][i], T[0][i], 1e-4 * (T[0][0] - 293.15));
}



TEST(MouldLedger, StepEnergyChangeIsSummedDirectly)
{
  // A first contact: 4 mJ/m into a die that holds ~1e6 J/m. The direct
  // per-step change keeps the digits that stored_energy() - E_before
  // loses at the size of the whole content.
  MouldSolver<2> solver(coarse_die(1, MassMatrix::lumped), MPI_COMM_SELF);
  EXPECT_EQ(solver.last_stored_energy_change(), 0.);
  const auto         &p = solver.interface_points();
  std::vector<double> heat(p.size(), 0.);
  for (std::size_t q = 0; q < p.size(); ++q)
    if (std::abs(p[q][1] - 0.01) < 1e-12 && std::abs(p[q][0] - 0.025) < 2e-3)
      heat[q] = 1e-3;
  const double Q  = std::accumulate(heat.begin(), heat.end(), 0.);
  const double e0 = solver.stored_energy();
  solver.set_interface_heat(heat);
  solver.advance(1e-3);
  const double direct     = solver.last_stored_energy_change();
  const double difference = solver.stored_energy() - e0;
  std::cout << "first contact " << Q << " J/m into " << e0
            << " J/m: direct change off by " << std::abs(direct - Q) / Q
            << ", difference of totals off by " << std::abs(difference - Q) / Q
            << " (relative)" << std::endl;
  EXPECT_NEAR(direct, Q, 1e-8 * Q);
  // and a large step: the two agree to the rounding of the totals
  std::fill(heat.begin(), heat.end(), 0.);
  for (std::size_t q = 0; q < p.size(); ++q)
    heat[q] = 1e3 * solver.interface_weights()[q];
  const double Q2 = std::accumulate(heat.begin(), heat.end(), 0.);
  const double e1 = solver.stored_energy();
  solver.set_interface_heat(heat);
  solver.advance(0.1);
  // measured 7e-15: the solver tolerances (CG 1e-13, Picard 1e-10 K)
  EXPECT_NEAR(solver.last_stored_energy_change(), Q2, 1e-12 * Q2);
  // stored_energy() sums 4 nodal terms per cell, each addition rounded at
  // the size of the running total: n eps E bounds its error (measured
  // 1.1e-8 J/m here, 1.5e-10 of the step's 70 J/m).
  const double bound =
    4. * solver.n_cells() * std::numeric_limits<double>::epsilon() * e1;
  EXPECT_NEAR(solver.last_stored_energy_change(),
              solver.stored_energy() - e1,
              bound);
}
