// MouldSolver::save_state()/load_state(): a mould restored from a state
// continues bitwise as the one that saved it (issue 7): temperatures, clock,
// heat ledgers, die-cycling phase.
#include "mould_test_cases.h"

#include <cmath>
#include <cstring>
#include <gtest/gtest.h>
#include <sphcast/common/state_archive.h>
#include <sphcast/fem/mould_solver.h>

using namespace sphcast;
using namespace sphcast::fem;
using namespace sphcast::fem::testing;

namespace
{
  /// Interface heat that differs from point to point and step to step.
  void
  deposit(MouldSolver<2> &solver, const unsigned int step)
  {
    std::vector<double> heat(solver.interface_points().size());
    for (unsigned int i = 0; i < heat.size(); ++i)
      heat[i] =
        1e4 * solver.interface_weights()[i] * (1. + std::cos(0.3 * i + step));
    solver.set_interface_heat(heat);
  }

  /// Run @p n steps of @p dt from step @p first, with interface heat on
  /// the even ones.
  void
  advance(MouldSolver<2>    &solver,
          const unsigned int first,
          const unsigned int n,
          const double       dt)
  {
    for (unsigned int k = first; k < first + n; ++k)
      {
        if (k % 2 == 0)
          deposit(solver, k);
        solver.advance(dt);
      }
  }

  void
  expect_bitwise_equal(const StateArchive &a, const StateArchive &b)
  {
    ASSERT_EQ(a.n_entries(), b.n_entries());
    for (const auto &[name, v] : a.real_entries())
      {
        const auto &w = b.reals(name);
        ASSERT_EQ(v.size(), w.size()) << name;
        EXPECT_EQ(std::memcmp(v.data(), w.data(), v.size() * sizeof(double)), 0)
          << name;
      }
    for (const auto &[name, v] : a.integer_entries())
      EXPECT_EQ(v, b.integers(name)) << name;
  }

  void
  expect_restart_is_bitwise(const MouldSettings &s, const double dt)
  {
    MouldSolver<2> a(s, MPI_COMM_SELF);
    advance(a, 0, 3, dt);
    StateArchive saved;
    a.save_state(saved);
    advance(a, 3, 4, dt);

    MouldSolver<2> b(s, MPI_COMM_SELF);
    b.load_state(saved);
    EXPECT_EQ(b.time(), saved.real("fem/time"));
    advance(b, 3, 4, dt);

    StateArchive end_a, end_b;
    a.save_state(end_a);
    b.save_state(end_b);
    expect_bitwise_equal(end_a, end_b);
    EXPECT_EQ(a.stored_energy(), b.stored_energy());
    EXPECT_EQ(a.boundary_heat_inflow(), b.boundary_heat_inflow());
    EXPECT_EQ(a.probe_temperatures(), b.probe_temperatures());
  }
} // namespace

TEST(MouldRestart, ThetaSchemeContinuesBitwise)
{
  expect_restart_is_bitwise(ledger_case(2), 1.);
}

TEST(MouldRestart, DieCyclingContinuesBitwise)
{
  MouldSettings s       = block(2,
                          {{0.03, 0.03, 0.}},
                          {{6, 6, 1}},
                          constant_material("die", 1000., 30., 500.));
  s.cavity_lower        = {{0.01, 0.01, 0.}};
  s.cavity_upper        = {{0.02, 0.02, 0.}};
  s.n_cycles            = 100;
  s.cycle_phases        = {{"contact", 0.25, 2000., 900.},
                           {"spray", 0.35, 500., 300.}};
  s.initial_temperature = 400.;
  // Steps that end inside a phase: the restart lands mid-cycle.
  expect_restart_is_bitwise(s, 0.1);
}

TEST(MouldRestart, RefusesAnotherMesh)
{
  MouldSolver<2> a(ledger_case(2), MPI_COMM_SELF);
  StateArchive   saved;
  a.save_state(saved);
  MouldSettings  other = block(2,
                              {{0.03, 0.03, 0.}},
                              {{4, 4, 1}},
                              constant_material("die", 1000., 30., 500.));
  MouldSolver<2> b(other, MPI_COMM_SELF);
  EXPECT_THROW(b.load_state(saved), std::runtime_error);
}
