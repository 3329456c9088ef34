// Accuracy of the mould solver against analytic solutions: manufactured
// solution (space and time orders), slab series, composite wall, two
// half-spaces in contact, radiative and convective cooling.
#include "mould_test_cases.h"

#include <cmath>
#include <gtest/gtest.h>
#include <sphcast/fem/mould_solver.h>
#include <sphcast/verification/mould_reference_cases.h>

using namespace sphcast::fem;
using namespace sphcast::fem::testing;

namespace
{
  constexpr double pi = M_PI;

  /// Slope of log(error) against log(h) by least squares.
  double
  fitted_order(const std::vector<double> &h, const std::vector<double> &e)
  {
    double       sx = 0, sy = 0, sxx = 0, sxy = 0;
    const double n = h.size();
    for (unsigned int i = 0; i < h.size(); ++i)
      {
        const double x = std::log(h[i]), y = std::log(e[i]);
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
      }
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
  }

  /// Steady manufactured solution (verification/mould_reference_cases.h, shared
  /// with `sphcast bench`): L2 error.
  double
  manufactured_error(const unsigned int degree, const unsigned int n)
  {
    return manufactured_solution(degree, n, MPI_COMM_SELF).l2_error;
  }

  /// Centre and off-centre temperature of the decaying mode
  /// T0 + A sin(pi x) sin(pi y) exp(-2 pi^2 t) after 0.1 s in @p n_steps.
  std::vector<double>
  decaying_mode(const double theta, const unsigned int n_steps)
  {
    MouldSettings s    = block(2,
                            {{1., 1., 1.}},
                            {{8, 8, 1}},
                            constant_material("unit", 1., 1., 1.));
    s.fe_degree        = 2;
    s.theta            = theta;
    s.linear_tolerance = 1e-14;
    s.boundaries = {condition({"outer"}, BoundaryType::temperature, 300.)};
    s.probes     = {{"centre", {{0.5, 0.5, 0.}}}, {"off", {{0.25, 0.3, 0.}}}};
    MouldSolver<2> solver(s, MPI_COMM_SELF);
    solver.set_temperature([](const std::array<double, 2> &x) {
      return 300. + 50. * std::sin(pi * x[0]) * std::sin(pi * x[1]);
    });
    for (unsigned int i = 0; i < n_steps; ++i)
      solver.advance(0.1 / n_steps);
    return solver.probe_temperatures();
  }

  double
  time_order(const double theta)
  {
    std::vector<std::vector<double>> T;
    for (const unsigned int n : {10u, 20u, 40u, 80u})
      T.push_back(decaying_mode(theta, n));
    std::vector<double> d, h;
    for (unsigned int i = 0; i + 1 < T.size(); ++i)
      {
        d.push_back(std::abs(T[i][0] - T[i + 1][0]) +
                    std::abs(T[i][1] - T[i + 1][1]));
        h.push_back(1. / (10 << i));
      }
    return fitted_order(h, d);
  }
} // namespace



TEST(MouldAccuracy, ManufacturedSolutionSpaceOrderQ1)
{
  std::vector<double> h, e;
  for (const unsigned int n : {8u, 16u, 32u})
    {
      h.push_back(1. / n);
      e.push_back(manufactured_error(1, n));
    }
  const double order = fitted_order(h, e);
  RecordProperty("order", std::to_string(order));
  std::cout << "Q1 L2 errors " << e[0] << " " << e[1] << " " << e[2]
            << " order " << order << std::endl;
  EXPECT_NEAR(order, 2., 0.2);
}



TEST(MouldAccuracy, ManufacturedSolutionSpaceOrderQ2)
{
  std::vector<double> h, e;
  for (const unsigned int n : {4u, 8u, 16u})
    {
      h.push_back(1. / n);
      e.push_back(manufactured_error(2, n));
    }
  const double order = fitted_order(h, e);
  std::cout << "Q2 L2 errors " << e[0] << " " << e[1] << " " << e[2]
            << " order " << order << std::endl;
  EXPECT_NEAR(order, 3., 0.2);
}



namespace
{
  /// L2 error at t = 0.05 s of the decaying mode T0 + A sin(pi x) sin(pi y)
  /// exp(-2 pi^2 t) on the unit square (walls at T0), Crank-Nicolson with
  /// dt = 2.5e-4 s: the time error (~1e-6 of the mode) lies far below the
  /// space error, so the fit measures the order in space of a transient,
  /// which the steady manufactured solution cannot (its capacity term
  /// vanishes).
  double
  transient_error(const unsigned int degree,
                  const unsigned int n,
                  const MassMatrix   mass)
  {
    MouldSettings s    = block(2,
                            {{1., 1., 1.}},
                            {{n, n, 1}},
                            constant_material("unit", 1., 1., 1.));
    s.fe_degree        = degree;
    s.mass_matrix      = mass;
    s.theta            = 0.5;
    s.linear_tolerance = 1e-14;
    s.boundaries = {condition({"outer"}, BoundaryType::temperature, 300.)};
    MouldSolver<2> solver(s, MPI_COMM_SELF);
    const double   A = 50.;
    solver.set_temperature([A](const std::array<double, 2> &x) {
      return 300. + A * std::sin(pi * x[0]) * std::sin(pi * x[1]);
    });
    for (unsigned int i = 0; i < 200; ++i)
      solver.advance(2.5e-4);
    const double decay = std::exp(-2. * pi * pi * solver.time());
    return solver.l2_error([A, decay](const std::array<double, 2> &x) {
      return 300. + A * decay * std::sin(pi * x[0]) * std::sin(pi * x[1]);
    });
  }
} // namespace



TEST(MouldAccuracy, TransientSpaceOrderLumpedAndConsistent)
{
  for (const unsigned int degree : {1u, 2u})
    for (const MassMatrix mass : {MassMatrix::lumped, MassMatrix::consistent})
      {
        std::vector<double> h, e;
        for (const unsigned int n : degree == 1 ?
                                      std::vector<unsigned int>{8, 16, 32} :
                                      std::vector<unsigned int>{4, 8, 16})
          {
            h.push_back(1. / n);
            e.push_back(transient_error(degree, n, mass));
          }
        const double order = fitted_order(h, e);
        std::cout << "transient Q" << degree
                  << (mass == MassMatrix::lumped ? " lumped" : " consistent")
                  << ": L2 errors " << e[0] << " " << e[1] << " " << e[2]
                  << " order " << order << std::endl;
        EXPECT_NEAR(order, degree + 1., 0.2);
      }
}



TEST(MouldAccuracy, BackwardEulerIsFirstOrderInTime)
{
  const double order = time_order(1.);
  std::cout << "backward Euler time order " << order << std::endl;
  EXPECT_NEAR(order, 1., 0.1);
}



TEST(MouldAccuracy, CrankNicolsonIsSecondOrderInTime)
{
  const double order = time_order(0.5);
  std::cout << "Crank-Nicolson time order " << order << std::endl;
  EXPECT_NEAR(order, 2., 0.1);
}



namespace
{
  /// Slab series (docs/model.md, Verification references): walls at 0 and l
  /// held at theta = 0, theta = 1 initially.
  double
  slab_series(const double x, const double l, const double alpha_t)
  {
    double theta = 0.;
    for (unsigned int n = 1; n < 400; n += 2)
      theta += 4. / (n * pi) * std::sin(n * pi * x / l) *
               std::exp(-double(n * n) * pi * pi * alpha_t / (l * l));
    return theta;
  }

  /// Largest relative deviation from the slab series at x = l/4, l/2 for
  /// alpha t / l^2 = 0.02, 0.05, 0.1, 0.2.
  double
  slab_deviation(const TimeScheme scheme)
  {
    const double l = 0.1, rho = 1000., k = 1., cp = 1000.,
                 alpha    = k / (rho * cp);
    MouldSettings s       = block(2,
                            {{l, l / 20, 1.}},
                            {{100, 1, 1}},
                            constant_material("slab", rho, k, cp));
    s.fe_degree           = 2;
    s.time_scheme         = scheme;
    s.initial_temperature = 373.15;
    s.boundaries          = {
               condition({"left", "right"}, BoundaryType::temperature, 293.15)};
    s.probes                    = {{"quarter", {{l / 4, l / 40, 0.}}},
                                   {"centre", {{l / 2, l / 40, 0.}}}};
    s.arkode_relative_tolerance = 1e-7;
    s.arkode_absolute_tolerance = 1e-5;
    MouldSolver<2> solver(s, MPI_COMM_SELF);
    double         worst = 0.;
    const double   dt    = scheme == TimeScheme::theta ? 1. : 20.;
    for (const double at : {0.02, 0.05, 0.1, 0.2})
      {
        const double t_end = at * l * l / alpha;
        while (solver.time() < t_end - 1e-9)
          solver.advance(std::min(dt, t_end - solver.time()));
        const auto T = solver.probe_temperatures();
        for (unsigned int i = 0; i < 2; ++i)
          {
            const double x     = (i == 0 ? 0.25 : 0.5) * l;
            const double theta = (T[i] - 293.15) / 80.;
            const double exact = slab_series(x, l, alpha * solver.time());
            worst = std::max(worst, std::abs(theta - exact) / exact);
          }
      }
    return worst;
  }
} // namespace



TEST(MouldAccuracy, SlabMatchesSeriesSolutionTheta)
{
  const double deviation = slab_deviation(TimeScheme::theta);
  std::cout << "slab, backward Euler dt = 1 s: largest relative deviation "
            << deviation << std::endl;
  EXPECT_LT(deviation, 0.005);
}



TEST(MouldAccuracy, SlabMatchesSeriesSolutionArkode)
{
  const double deviation = slab_deviation(TimeScheme::arkode);
  std::cout << "slab, ARKODE: largest relative deviation " << deviation
            << std::endl;
  EXPECT_LT(deviation, 0.005);
}



TEST(MouldAccuracy, SteadyCompositeWallInterfaceTemperature)
{
  // sand-like wall 0..0.04 m, copper 0.04..0.1 m, 700 °C on the left,
  // convection h = 500 to 20 °C on the right: series resistances.
  const double k1 = 0.65, k2 = 390., h = 500., T1 = 973.15, Tinf = 293.15,
               a = 0.04, b = 0.06;
  MouldSettings s  = block(2,
                          {{0.1, 0.01, 1.}},
                          {{10, 1, 1}},
                          constant_material("sand", 1600., k1, 900.));
  s.material_boxes = {{"chill", {{{{0.04, 0., 0.}}, {{0.1, 0.01, 0.}}}}}};
  s.materials.push_back(
    {"chill", constant_material("copper", 8900., k2, 385.)});
  s.boundaries       = {condition({"left"}, BoundaryType::temperature, T1),
                        condition({"right"}, BoundaryType::convection, Tinf, h)};
  s.linear_tolerance = 1e-14;
  s.probes           = {{"interface", {{a, 0.005, 0.}}}};
  MouldSolver<2> solver(s, MPI_COMM_SELF);
  solver.advance(1e15);
  const double q     = (T1 - Tinf) / (a / k1 + b / k2 + 1. / h);
  const double exact = T1 - q * a / k1;
  const double T     = solver.probe_temperatures()[0];
  std::cout << "composite wall interface " << T << " K, exact " << exact
            << " K, relative error " << std::abs(T - exact) / exact
            << std::endl;
  EXPECT_NEAR(T, exact, 1e-8 * exact);
}



TEST(MouldAccuracy, HalfSpacesInContact)
{
  // A356 at 600 °C against H13 at 200 °C: the contact temperature is
  // (e1 T1 + e2 T2)/(e1 + e2), e = sqrt(k rho c), at every t > 0.
  const auto    lib = mould_material_library();
  const auto   &al = lib.at("a356_solid"), &st = lib.at("h13_steel");
  MouldSettings s  = block(2, {{0.2, 0.002, 1.}}, {{400, 1, 1}}, al);
  s.fe_degree      = 2;
  s.material_boxes = {{"steel", {{{{0.1, 0., 0.}}, {{0.2, 0.002, 0.}}}}}};
  s.materials.push_back({"steel", st});
  s.probes = {{"contact", {{0.1, 0.001, 0.}}}};
  MouldSolver<2> solver(s, MPI_COMM_SELF);
  const double   T1 = 873.15, T2 = 473.15;
  solver.set_temperature(
    [&](const std::array<double, 2> &x) { return x[0] <= 0.1 ? T1 : T2; });
  const double e1    = std::sqrt(al.conductivity.value(T1) * al.density *
                              al.specific_heat.value(T1));
  const double e2    = std::sqrt(st.conductivity.value(T2) * st.density *
                              st.specific_heat.value(T2));
  const double exact = (e1 * T1 + e2 * T2) / (e1 + e2);
  double       worst = 0.;
  for (const double t_check : {0.5, 1., 2.})
    {
      while (solver.time() < t_check - 1e-9)
        solver.advance(0.005);
      const double T = solver.probe_temperatures()[0];
      worst          = std::max(worst, std::abs(T - exact) / (exact - 273.15));
    }
  std::cout << "contact temperature exact " << exact - 273.15
            << " °C, largest relative deviation (in °C) " << worst << std::endl;
  EXPECT_LT(worst, 0.01);
}



TEST(MouldAccuracy, RadiativeCoolingOfAThinPlate)
{
  // k so large that the plate is isothermal: rho c L dT/dt = -eps sigma T^4,
  // T = (T0^-3 + 3 eps sigma t/(rho c L))^(-1/3).
  const double  rho = 1000., cp = 1000., L = 0.01, eps = 0.9, T0 = 1273.15;
  MouldSettings s = block(2,
                          {{L, 0.01, 1.}},
                          {{2, 2, 1}},
                          constant_material("plate", rho, 1e7, cp));
  s.boundaries    = {
       condition({"right"}, BoundaryType::radiation, 0., 0., 0., eps)};
  s.theta               = 0.5;
  s.initial_temperature = T0;
  s.nonlinear_tolerance = 1e-10;
  s.probes              = {{"plate", {{0.005, 0.005, 0.}}}};
  MouldSolver<2> solver(s, MPI_COMM_SELF);
  for (unsigned int i = 0; i < 300; ++i)
    solver.advance(0.1);
  const double sigma = 5.670374419e-8;
  const double exact =
    std::pow(std::pow(T0, -3.) +
               3. * eps * sigma * solver.time() / (rho * cp * L),
             -1. / 3.);
  const double T    = solver.probe_temperatures()[0];
  const double mean = 273.15 + solver.stored_energy() / (rho * cp * L * 0.01);
  std::cout << "radiative cooling T " << T << " K, mean " << mean
            << " K, exact " << exact << " K" << std::endl;
  EXPECT_NEAR(T, exact, 1e-5 * (T0 - exact));
  EXPECT_NEAR(mean, exact, 1e-5 * (T0 - exact));
  EXPECT_GT(T0 - T, 100.);
}



namespace
{
  /// Lumped mould heated from its cavity by melt cooling linearly,
  /// T_m = a - b t, through the IHTC h: T = T_m + b tau + (T0 - a - b tau)
  /// exp(-t/tau), tau = rho c V/(h A).
  double
  melt_contact_deviation(const TimeScheme scheme)
  {
    const double rho = 1000., cp = 500., h = 800., a = 973.15, b = 2.,
                 T0         = 293.15;
    MouldSettings s         = block(2,
                            {{0.03, 0.03, 1.}},
                            {{3, 3, 1}},
                            constant_material("lumped", rho, 1e7, cp));
    s.time_scheme           = scheme;
    s.cavity_lower          = {{0.01, 0.01, 0.}};
    s.cavity_upper          = {{0.02, 0.02, 0.}};
    s.cavity_condition.type = BoundaryType::melt_contact;
    s.cavity_condition.temperature =
      PiecewiseLinear({0., 100.}, {a, a - 100. * b});
    s.cavity_condition.heat_transfer_coefficient = PiecewiseLinear(h);
    s.initial_temperature                        = T0;
    s.theta                                      = 0.5;
    s.arkode_relative_tolerance                  = 1e-6;
    s.arkode_absolute_tolerance                  = 1e-4;
    s.probes = {{"corner", {{0.001, 0.001, 0.}}}};
    MouldSolver<2> solver(s, MPI_COMM_SELF);
    double         area = 0.;
    for (const double w : solver.interface_weights())
      area += w;
    EXPECT_NEAR(area, 0.04, 1e-15);
    const double tau   = rho * cp * 8e-4 / (h * 0.04);
    double       worst = 0.;
    for (unsigned int i = 0; i < 80; ++i)
      {
        solver.advance(0.25);
        const double t = solver.time();
        const double exact =
          a - b * t + b * tau + (T0 - a - b * tau) * std::exp(-t / tau);
        // the mean temperature from the stored energy, and the far corner
        const double mean = 273.15 + solver.stored_energy() / (rho * cp * 8e-4);
        worst             = std::max(
          {worst,
                       std::abs(mean - exact) / (exact - T0),
                       std::abs(solver.probe_temperatures()[0] - exact) / (exact - T0)});
      }
    return worst;
  }
} // namespace



TEST(MouldAccuracy, MeltContactHistoryThroughIhtcTheta)
{
  const double deviation = melt_contact_deviation(TimeScheme::theta);
  std::cout
    << "melt contact (Crank-Nicolson, dt = 0.25 s): largest relative deviation "
    << deviation << std::endl;
  EXPECT_LT(deviation, 1e-3);
}



TEST(MouldAccuracy, MeltContactHistoryThroughIhtcArkode)
{
  const double deviation = melt_contact_deviation(TimeScheme::arkode);
  std::cout << "melt contact (ARKODE): largest relative deviation " << deviation
            << std::endl;
  EXPECT_LT(deviation, 1e-3);
}
