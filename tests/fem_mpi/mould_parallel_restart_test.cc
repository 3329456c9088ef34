// MouldSolver::save_state()/load_state() on 2 MPI ranks: the archive holds
// the whole temperature vector on every rank (gathered), and a solver
// restored from it continues bitwise as the one that saved.
#include "../fem/mould_test_cases.h"

#include <cstring>
#include <deal.II/base/mpi.h>
#include <gtest/gtest.h>
#include <sphcast/common/state_archive.h>
#include <sphcast/fem/mould_solver.h>

using namespace sphcast;
using namespace sphcast::fem;
using namespace sphcast::fem::testing;

TEST(MouldParallelRestart, TwoRanksContinueBitwise)
{
  ASSERT_EQ(dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD), 2u);
  const MouldSettings s = ledger_case(2);
  MouldSolver<2>      a(s, MPI_COMM_WORLD);
  auto                heat_step = [](MouldSolver<2> &m, const int k) {
    std::vector<double> heat(m.interface_points().size());
    for (unsigned int i = 0; i < heat.size(); ++i)
      heat[i] = 1e4 * m.interface_weights()[i] * (1. + 0.1 * ((i + k) % 5));
    m.set_interface_heat(heat);
    m.advance(1.);
  };
  for (int k = 0; k < 3; ++k)
    heat_step(a, k);
  StateArchive saved;
  a.save_state(saved);
  EXPECT_EQ(saved.reals("fem/temperature").size(), a.n_dofs());
  // Every rank holds the same, whole vector.
  const double local_sum = [&] {
    double sum = 0.;
    for (const double T : saved.reals("fem/temperature"))
      sum += T;
    return sum;
  }();
  EXPECT_EQ(dealii::Utilities::MPI::max(local_sum, MPI_COMM_WORLD),
            dealii::Utilities::MPI::min(local_sum, MPI_COMM_WORLD));
  for (int k = 3; k < 6; ++k)
    heat_step(a, k);

  MouldSolver<2> b(s, MPI_COMM_WORLD);
  b.load_state(saved);
  for (int k = 3; k < 6; ++k)
    heat_step(b, k);
  StateArchive end_a, end_b;
  a.save_state(end_a);
  b.save_state(end_b);
  const auto &Ta = end_a.reals("fem/temperature"),
             &Tb = end_b.reals("fem/temperature");
  ASSERT_EQ(Ta.size(), Tb.size());
  EXPECT_EQ(std::memcmp(Ta.data(), Tb.data(), Ta.size() * sizeof(double)), 0);
  EXPECT_EQ(a.stored_energy(), b.stored_energy());
  EXPECT_EQ(a.boundary_heat_inflow(), b.boundary_heat_inflow());
  EXPECT_EQ(a.time(), b.time());
}
