// One-phase Stefan (St = 0.1, 1) and two-phase Neumann solidification of a
// pure metal by the enthalpy method (docs/model.md, Verification references).
#include "heat_test_scenes.h"

#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <sphcast/sph/heat/thermal_solver.h>

using namespace sphcast::sph;
using namespace sphcast::sph::heat_test;

namespace
{
  constexpr double rho = 2500., c = 1000., T_m = 933.47;

  // pure_metal, stefan_settings, solid_thickness and stefan_error are in
  // verification/heat_reference_scenes.h (shared with `sphcast bench`).
} // namespace



TEST(SolidificationStefan, TranscendentalRootsMatchDesignTable)
{
  EXPECT_NEAR(stefan_lambda(0.1), 0.220016, 1e-6);
  EXPECT_NEAR(stefan_lambda(0.25), 0.340082, 1e-6);
  EXPECT_NEAR(stefan_lambda(0.5), 0.464786, 1e-6);
  EXPECT_NEAR(stefan_lambda(1.0), 0.620063, 1e-6);
  // Neumann with a liquid at the melting point is the one-phase problem.
  EXPECT_NEAR(neumann_lambda(1., 1., 1., 1., 1000., 1e5, T_m, T_m, T_m - 100.),
              stefan_lambda(1.0),
              1e-9);
}



TEST(SolidificationStefan, OnePhaseFrontWithinThreePercent)
{
  for (const double St : {0.1, 1.0})
    {
      const auto [e25, e50] = stefan_error(St, 40);
      std::printf(
        "Stefan St=%.1f n=40: front error %.4f at s=l/4, %.4f at s=l/2\n",
        St,
        e25,
        e50);
      EXPECT_LT(std::abs(e25), 0.03) << "St = " << St;
      EXPECT_LT(std::abs(e50), 0.03) << "St = " << St;
    }
}



TEST(SolidificationStefan, OnePhaseErrorFallsWithResolution)
{
  for (const double St : {0.1, 1.0})
    {
      // First order, like the slab: halving dp must at least cut the error
      // by a factor 1.6.
      const double e10 = std::abs(stefan_error(St, 10).second);
      const double e20 = std::abs(stefan_error(St, 20).second);
      std::printf("Stefan St=%.1f: |error| at s=l/2: n=10 %.4f, n=20 %.4f\n",
                  St,
                  e10,
                  e20);
      EXPECT_LT(e20, e10 / 1.6);
    }
}



namespace
{
  /// The two-phase Neumann case with @p integration; returns the steps.
  unsigned int
  check_neumann(const ThermalIntegration integration)
  {
    // k_s = 100, k_l = 50 W/mK, liquid 50 K superheated, wall 100 K below
    // T_m, St = 1. Semi-infinite: the far end is held at T0, far beyond the
    // thermal layer of the liquid.
    const double k_s = 100., k_l = 50., T_w = T_m - 100., T0 = T_m + 50.;
    const double L = 1e5, l = 0.2;
    const double alpha_s = k_s / (rho * c), alpha_l = k_l / (rho * c);
    const double lambda =
      neumann_lambda(k_s, k_l, alpha_s, alpha_l, c, L, T0, T_m, T_w);
    Strip<2> strip(l, 80, rho);
    for (std::size_t i = 0; i < strip.particles.n_particles(); ++i)
      if (strip.particles.position[i][0] > l)
        strip.particles.material[i] = 3;
    ThermalSolver<2> solver(stefan_settings(L, T_w, T0, k_s, k_l), strip.h);
    solver.set_wall_type(3, ThermalWallType::fixed_temperature, 0.);
    solver.initialise(strip.particles);
    for (std::size_t i = 0; i < strip.particles.n_particles(); ++i)
      if (strip.particles.material[i] == 3)
        solver.set_temperature(strip.particles, i, T0);
    solver.restart_ledger(strip.particles);

    const double       s_exact = 0.04;
    const double       t       = std::pow(s_exact / (2. * lambda), 2) / alpha_s;
    const unsigned int steps =
      run_to(solver, strip.particles, strip.cells, t, {}, integration);
    const double s_sph = solid_thickness(strip, 8);

    const double nu  = std::sqrt(alpha_s / alpha_l);
    double       e_T = 0.;
    for (std::size_t i = 0; i < strip.particles.n_particles(); ++i)
      if (strip.particles.kind[i] == ParticleKind::fluid)
        {
          const double x = strip.particles.position[i][0];
          const double T_exact =
            x < s_exact ?
              T_w + (T_m - T_w) * std::erf(x / (2. * std::sqrt(alpha_s * t))) /
                      std::erf(lambda) :
              T0 - (T0 - T_m) * std::erfc(x / (2. * std::sqrt(alpha_l * t))) /
                     std::erfc(lambda * nu);
          e_T =
            std::max(e_T, std::abs(strip.particles.temperature[i] - T_exact));
        }
    std::printf("Neumann lambda=%.6f: front %.5f m vs %.5f m (error %.4f), "
                "max |T error| %.3f K of %.0f K\n",
                lambda,
                s_sph,
                s_exact,
                s_sph / s_exact - 1.,
                e_T,
                T0 - T_w);
    EXPECT_NEAR(s_sph / s_exact, 1., 0.03);
    EXPECT_LT(e_T / (T0 - T_w), 0.03);
    return steps;
  }
} // namespace



TEST(SolidificationNeumann, TwoPhaseFrontAndTemperatures)
{
  check_neumann(ThermalIntegration::explicit_euler);
}



TEST(SolidificationNeumann, TwoPhaseImplicitAtTheSameTolerancesInFewerSteps)
{
  // The same case, backward Euler at the default tolerance.
  const unsigned int n_implicit =
    check_neumann(ThermalIntegration::implicit_euler);
  const unsigned int n_explicit =
    check_neumann(ThermalIntegration::explicit_euler);
  std::printf("Neumann: %u implicit steps, %u explicit\n",
              n_implicit,
              n_explicit);
  EXPECT_LT(n_implicit * 3, n_explicit);
}
