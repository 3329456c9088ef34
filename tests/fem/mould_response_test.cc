// MouldSolver::sample_response(): the answer of the last step's linear
// system to an interface load alone, which the coupling reads as the
// mould's part of the melt-mould loop's stiffness.
#include "mould_test_cases.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <sphcast/common/state_archive.h>
#include <sphcast/fem/mould_solver.h>

using namespace sphcast;
using namespace sphcast::fem;
using namespace sphcast::fem::testing;

namespace
{
  /// A 50 x 30 mm H13 block (constant properties: the step is linear) with
  /// a 30 x 20 mm cavity open at the top, 1 mm cells, at 200 °C, convection
  /// to 20 °C outside.
  MouldSettings
  linear_die(const TimeScheme scheme)
  {
    MouldSettings s =
      block(2,
            {{0.05, 0.03, 0.}},
            {{50, 30, 1}},
            constant_material("h13_constant", 7800., 27., 460.));
    s.cavity_lower        = {{0.01, 0.01, 0.}};
    s.cavity_upper        = {{0.04, 0.03, 0.}};
    s.initial_temperature = 473.15;
    s.linear_tolerance    = 1e-13;
    s.time_scheme         = scheme;
    s.boundaries          = {
               condition({"outer"}, BoundaryType::convection, 293.15, 10.)};
    return s;
  }

  /// Wall-particle-like samples 0.25, 0.75 and 1.25 mm under the cavity
  /// floor, every 0.5 mm along it.
  std::vector<std::array<double, 2>>
  floor_samples()
  {
    std::vector<std::array<double, 2>> points;
    for (unsigned int i = 1; i < 60; ++i)
      for (const double depth : {0.25e-3, 0.75e-3, 1.25e-3})
        points.push_back({{0.01 + 0.5e-3 * i, 0.01 - depth}});
    return points;
  }

  /// Heat [J/m] per interface point: @p flux [W/m^2] for @p dt [s] on the
  /// cavity floor between x0 and x1 [m].
  std::vector<double>
  floor_heat(const MouldSolver<2> &solver,
             const double          flux,
             const double          dt,
             const double          x0,
             const double          x1)
  {
    const auto         &p = solver.interface_points();
    const auto         &w = solver.interface_weights();
    std::vector<double> heat(p.size(), 0.);
    for (std::size_t q = 0; q < p.size(); ++q)
      if (std::abs(p[q][1] - 0.01) < 1e-12 && p[q][0] >= x0 && p[q][0] <= x1)
        heat[q] = flux * w[q] * dt;
    return heat;
  }
} // namespace

TEST(MouldResponse, IsTheStepsAnswerToTheLoadAlone)
{
  // Step 1 heats the floor; step 2 is taken twice from the same state, with
  // a load Q and with Q + dQ. The mould is linear, so the second run's
  // samples differ from the first's by exactly the response to dQ, which
  // sample_response(dQ) gives after either run (the same matrix).
  MouldSolver<2> solver(linear_die(TimeScheme::theta), MPI_COMM_SELF);
  solver.set_sample_points(floor_samples());
  const double dt = 0.02;
  EXPECT_TRUE(
    solver.sample_response(floor_heat(solver, 1e6, dt, 0., 1.)).empty())
    << "no step taken yet: no matrix to answer with";
  solver.set_interface_heat(floor_heat(solver, 2e6, dt, 0., 1.));
  solver.advance(dt);
  StateArchive snapshot;
  solver.save_state(snapshot);

  const auto Q  = floor_heat(solver, 1.5e6, dt, 0., 1.);
  const auto dQ = floor_heat(solver, 4e5, dt, 0.02, 0.03);
  solver.set_interface_heat(Q);
  solver.advance(dt);
  const auto T_base = solver.sample_temperatures();

  solver.load_state(snapshot);
  std::vector<double> Q_more(Q);
  for (std::size_t q = 0; q < Q.size(); ++q)
    Q_more[q] += dQ[q];
  solver.set_interface_heat(Q_more);
  solver.advance(dt);
  const auto T_more   = solver.sample_temperatures();
  const auto response = solver.sample_response(dQ);

  ASSERT_EQ(response.size(), T_more.size());
  double largest = 0., worst = 0.;
  for (std::size_t s = 0; s < response.size(); ++s)
    {
      largest = std::max(largest, std::abs(T_more[s] - T_base[s]));
      worst = std::max(worst, std::abs(response[s] - (T_more[s] - T_base[s])));
    }
  // dQ = 8 kJ/m^2 over 10 mm warms the samples under it by about
  // dQ / (rho c sqrt(alpha dt)) = 5.6 K; CG stops at 1e-13 of the load.
  EXPECT_GT(largest, 1.);
  EXPECT_LT(worst, 1e-9 * largest);
  // The coupling's solve, stopped at 1e-4 of the load: its stiffness
  // needs a few digits.
  const auto coarse = solver.sample_response(dQ, 1e-4);
  ASSERT_EQ(coarse.size(), response.size());
  double coarse_worst = 0.;
  for (std::size_t s = 0; s < response.size(); ++s)
    coarse_worst = std::max(coarse_worst, std::abs(coarse[s] - response[s]));
  std::printf("response: largest %.4f K; stopped at 1e-4 of the load, off "
              "by %.2e of it\n",
              largest,
              coarse_worst / largest);
  EXPECT_LT(coarse_worst, 1e-3 * largest);
  // Samples under the load answer most, the nearest the surface more than
  // those deeper; samples 10 mm to the side hardly at all.
  const auto at = [&](const double x, const unsigned int row) {
    const std::size_t i =
      static_cast<std::size_t>(std::lround((x - 0.01) / 0.5e-3)) - 1;
    return response[3 * i + row];
  };
  EXPECT_GT(at(0.025, 0), at(0.025, 1));
  EXPECT_GT(at(0.025, 1), at(0.025, 2));
  EXPECT_LT(at(0.0375, 0), 1e-3 * at(0.025, 0));
}

TEST(MouldResponse, IsEmptyWithArkode)
{
  // ARKODE keeps no step matrix: the coupling then measures the stiffness
  // from the samples' change alone.
  MouldSolver<2> solver(linear_die(TimeScheme::arkode), MPI_COMM_SELF);
  solver.set_sample_points(floor_samples());
  solver.set_interface_heat(floor_heat(solver, 2e6, 0.02, 0., 1.));
  solver.advance(0.02);
  EXPECT_TRUE(
    solver.sample_response(floor_heat(solver, 1e6, 0.02, 0., 1.)).empty());
}
