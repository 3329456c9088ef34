// The energy ledger: change of stored energy = heat that crossed the
// boundaries, for the theta scheme (to solver tolerance), ARKODE, and the
// coupled interface heat (to round-off).
#include "mould_test_cases.h"

#include <cmath>
#include <filesystem>
#include <gtest/gtest.h>
#include <numeric>
#include <sphcast/fem/mould_solver.h>

using namespace sphcast::fem;
using namespace sphcast::fem::testing;

namespace
{
  /// |Delta E - inflow| / |Delta E| after @p n_steps of @p dt.
  template <int dim>
  double
  ledger_error(MouldSettings      s,
               const unsigned int n_steps,
               const double       dt,
               double            *delta_e = nullptr)
  {
    MouldSolver<dim> solver(s, MPI_COMM_SELF);
    const double     e0 = solver.stored_energy();
    for (unsigned int i = 0; i < n_steps; ++i)
      solver.advance(dt);
    const double de = solver.stored_energy() - e0;
    if (delta_e)
      *delta_e = de;
    return std::abs(de - solver.boundary_heat_inflow()) / std::abs(de);
  }
} // namespace



TEST(MouldLedger, BackwardEulerNonlinearSand2d)
{
  double       de  = 0.;
  const double err = ledger_error<2>(ledger_case(2), 20, 1., &de);
  std::cout << "2D BE ledger: Delta E = " << de << " J/m, relative error "
            << err << std::endl;
  EXPECT_GT(de, 1e4);
  EXPECT_LT(err, 1e-9);
}



TEST(MouldLedger, CrankNicolsonNonlinearSand2d)
{
  MouldSettings s  = ledger_case(2);
  s.theta          = 0.5;
  const double err = ledger_error<2>(s, 20, 1.);
  std::cout << "2D CN ledger relative error " << err << std::endl;
  EXPECT_LT(err, 1e-9);
}



TEST(MouldLedger, BackwardEulerNonlinearSand3d)
{
  double       de  = 0.;
  const double err = ledger_error<3>(ledger_case(3), 5, 2., &de);
  std::cout << "3D BE ledger: Delta E = " << de << " J, relative error " << err
            << std::endl;
  EXPECT_GT(de, 1e2);
  EXPECT_LT(err, 1e-9);
}



TEST(MouldLedger, ArkodeWithoutPrescribedTemperatures)
{
  // ARKODE's heat is Simpson's rule on each call (ends and mid-point of
  // the dense output): fourth order in the call interval, not solver
  // tolerance; checked at that level.
  MouldSettings s = ledger_case(2);
  s.boundaries.erase(s.boundaries.begin());
  s.time_scheme = TimeScheme::arkode;
  s.materials   = {{"mould", constant_material("sand", 1600., 0.6, 1000.)}};
  s.arkode_relative_tolerance = 1e-7;
  s.arkode_absolute_tolerance = 1e-5;
  s.boundaries[0].emissivity  = 0.;
  double       de             = 0.;
  const double err            = ledger_error<2>(s, 40, 0.25, &de);
  std::cout << "2D ARKODE ledger: Delta E = " << de << ", relative error "
            << err << std::endl;
  EXPECT_LT(err, 1e-6);
}



TEST(MouldLedger, InterfaceHeatIsDepositedExactly)
{
  // An adiabatic steel die with a cavity: all heat comes through
  // set_interface_heat, so the stored energy grows by exactly its sum.
  MouldSettings s    = block(2,
                          {{0.12, 0.08, 0.}},
                          {{12, 8, 1}},
                          mould_material_library().at("h13_steel"));
  s.cavity_lower     = {{0.03, 0.03, 0.}};
  s.cavity_upper     = {{0.09, 0.06, 0.}};
  s.fe_degree        = 2;
  s.linear_tolerance = 1e-13;
  MouldSolver<2> solver(s, MPI_COMM_SELF);
  const auto    &w = solver.interface_weights();
  EXPECT_NEAR(std::accumulate(w.begin(), w.end(), 0.),
              2 * (0.06 + 0.03),
              1e-15);
  // normals point out of the mould, into the cavity: at the cavity's left
  // wall (x = 0.03) they point in +x
  for (unsigned int i = 0; i < w.size(); ++i)
    {
      if (std::abs(solver.interface_points()[i][0] - 0.03) < 1e-12)
        EXPECT_NEAR(solver.interface_normals()[i][0], 1., 1e-12);
    }
  const double e0    = solver.stored_energy();
  double       total = 0.;
  for (unsigned int step = 0; step < 3; ++step)
    {
      std::vector<double> heat(w.size());
      for (unsigned int i = 0; i < heat.size(); ++i)
        heat[i] = w[i] * 1e5 * (1. + 0.5 * std::sin(i + step));
      total += std::accumulate(heat.begin(), heat.end(), 0.);
      solver.set_interface_heat(heat);
      solver.advance(0.5);
    }
  const double de = solver.stored_energy() - e0;
  std::cout << "interface heat " << total << " J/m, Delta E " << de
            << " J/m, relative difference " << std::abs(de - total) / total
            << std::endl;
  EXPECT_NEAR(solver.boundary_heat_inflow(), total, 1e-13 * total);
  EXPECT_NEAR(de, total, 1e-10 * total);
  // the heated surface is warmer than the far corner
  const auto T = solver.interface_temperatures();
  EXPECT_GT(*std::min_element(T.begin(), T.end()), s.initial_temperature);
}



TEST(MouldLedger, PrescribedFluxAddsExactlyItsHeat)
{
  // q = 2e4 W/m^2 into the top of an otherwise adiabatic copper block for
  // 10 s: Delta E = q * width * t, also with nonlinear iterations off.
  MouldSettings s = block(2,
                          {{0.05, 0.02, 0.}},
                          {{10, 4, 1}},
                          mould_material_library().at("copper"));
  s.boundaries = {condition({"top"}, BoundaryType::heat_flux, 293.15, 0., 2e4)};
  s.linear_tolerance = 1e-13;
  MouldSolver<2> solver(s, MPI_COMM_SELF);
  const double   e0 = solver.stored_energy();
  for (unsigned int i = 0; i < 10; ++i)
    solver.advance(1.);
  const double expected = 2e4 * 0.05 * 10.;
  EXPECT_NEAR(solver.boundary_heat_inflow(), expected, 1e-12 * expected);
  EXPECT_NEAR(solver.stored_energy() - e0, expected, 1e-9 * expected);
}



TEST(MouldLedger, WriteOutputProducesVtu)
{
  MouldSettings  s = ledger_case(2);
  MouldSolver<2> solver(s, MPI_COMM_SELF);
  solver.advance(1.);
  const std::string dir =
    std::string(SPHCAST_TEST_OUTPUT_DIR) + "/mould_output";
  std::filesystem::create_directories(dir);
  const std::string name = solver.write_output(dir, 3);
  EXPECT_EQ(name, "mould_00003.vtu");
  EXPECT_GT(std::filesystem::file_size(dir + "/" + name), 1000u);
}
