// Die cycling phases and the coupling's sample points.
#include "mould_test_cases.h"

#include <cmath>
#include <gtest/gtest.h>
#include <sphcast/fem/mould_solver.h>

using namespace sphcast::fem;
using namespace sphcast::fem::testing;

TEST(MouldCycling, LumpedDieReachesTheAnalyticPeriodicState)
{
  // An isothermal die (huge k) whose cavity sees phase 1 (h1, T1) for d1,
  // then phase 2 (h2, T2) for d2. Per phase T relaxes exponentially with
  // tau = rho c V/(h A); the periodic state T* at the cycle end solves
  // T* = T2 + (T1 + (T* - T1) a1 - T2) a2, a = exp(-d/tau).
  const double  rho = 1000., cp = 500., V = 8e-4, A = 0.04;
  const double  h1 = 2000., T1 = 900., d1 = 2., h2 = 500., T2 = 300., d2 = 3.;
  MouldSettings s       = block(2,
                          {{0.03, 0.03, 0.}},
                          {{3, 3, 1}},
                          constant_material("die", rho, 1e7, cp));
  s.cavity_lower        = {{0.01, 0.01, 0.}};
  s.cavity_upper        = {{0.02, 0.02, 0.}};
  s.n_cycles            = 1000;
  s.cycle_phases        = {{"contact", d1, h1, T1}, {"spray", d2, h2, T2}};
  s.initial_temperature = 400.;
  s.theta               = 0.5;
  MouldSolver<2> solver(s, MPI_COMM_SELF);
  const double   a1 = std::exp(-d1 * h1 * A / (rho * cp * V)),
               a2   = std::exp(-d2 * h2 * A / (rho * cp * V));
  const double periodic =
    (T2 * (1. - a2) + T1 * (1. - a1) * a2) / (1. - a1 * a2);
  double previous = 0., change = 0.;
  for (unsigned int cycle = 0; cycle < 20; ++cycle)
    {
      for (unsigned int i = 0; i < 50; ++i)
        solver.advance(0.1);
      const double T = 273.15 + solver.stored_energy() / (rho * cp * V);
      change         = std::abs(T - previous);
      previous       = T;
    }
  std::cout << "die cycle end temperature " << previous << " K, periodic state "
            << periodic << " K, last cycle change " << change << " K"
            << std::endl;
  EXPECT_NEAR(previous, periodic, 1e-3 * (T1 - T2));
  EXPECT_LT(change, 0.05);
}



TEST(MouldCycling, SamplePointsInsideAndOutsideTheMesh)
{
  // Linear steady profile in a sand wall: T = 1000 - 5000 x on [0, 0.1].
  MouldSettings s = block(2,
                          {{0.1, 0.02, 0.}},
                          {{10, 2, 1}},
                          mould_material_library().at("silica_sand"));
  s.boundaries    = {condition({"left"}, BoundaryType::temperature, 1000.),
                     condition({"right"}, BoundaryType::temperature, 500.)};
  s.materials     = {{"mould", constant_material("wall", 1600., 1., 1000.)}};
  MouldSolver<2> solver(s, MPI_COMM_SELF);
  solver.advance(1e12);
  solver.set_sample_points(
    {{{0.025, 0.01}}, {{0.1 + 0.001, 0.005}}, {{0.05, -0.002}}});
  const auto T = solver.sample_temperatures();
  ASSERT_EQ(T.size(), 3u);
  EXPECT_NEAR(T[0], 1000. - 5000. * 0.025, 1e-6);
  // outside: the nearest point of the nearest cell
  EXPECT_NEAR(T[1], 500., 1e-6);
  EXPECT_NEAR(T[2], 1000. - 5000. * 0.05, 1e-6);
  const auto k = solver.sample_conductivities();
  EXPECT_DOUBLE_EQ(k[0], 1.);
}



TEST(MouldCycling, SampleConductivityFollowsTheTable)
{
  MouldSettings s       = block(2,
                          {{0.1, 0.02, 0.}},
                          {{10, 2, 1}},
                          mould_material_library().at("silica_sand"));
  s.initial_temperature = 273.15 + 400.;
  MouldSolver<2> solver(s, MPI_COMM_SELF);
  solver.set_sample_points({{{0.05, 0.01}}});
  EXPECT_NEAR(solver.sample_conductivities()[0], 0.65 - 2.5e-4 * 400., 1e-12);
  EXPECT_NEAR(solver.sample_temperatures()[0], 673.15, 1e-9);
}



TEST(MouldRefinement, KellyRefinementKeepsTheLedgerAndTheCap)
{
  // The melt heats the cavity wall: the estimator refines there. The
  // solution transfer's energy change is booked separately, so the ledger
  // still closes to solver tolerance.
  MouldSettings s        = ledger_case(2);
  s.adaptive_refinement  = true;
  s.refinement_interval  = 2;
  s.max_refinement_level = 2;
  s.max_cells            = 300;
  MouldSolver<2>      solver(s, MPI_COMM_SELF);
  const unsigned long cells0 = solver.n_cells();
  const double        e0     = solver.stored_energy();
  for (unsigned int i = 0; i < 8; ++i)
    solver.advance(1.);
  EXPECT_GT(solver.n_cells(), cells0);
  EXPECT_LE(solver.n_cells(),
            300u + 3u * 4u); // cap, plus one refinement's overshoot
  const double de    = solver.stored_energy() - e0;
  const double error = std::abs(de - solver.boundary_heat_inflow() -
                                solver.refinement_energy_change()) /
                       std::abs(de);
  std::cout << "refined " << cells0 << " -> " << solver.n_cells()
            << " cells; remap energy " << solver.refinement_energy_change()
            << " J/m of " << de << "; ledger error " << error << std::endl;
  EXPECT_LT(error, 1e-9);
  // interface points were rebuilt on the refined cavity wall
  double area = 0.;
  for (const double w : solver.interface_weights())
    area += w;
  EXPECT_NEAR(area, 2 * (0.06 + 0.03), 1e-14);
}
