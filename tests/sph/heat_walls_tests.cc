// Thermal walls: interfacial heat-transfer coefficient against the exact
// slab solution with convective faces, adiabatic walls, energy ledger with
// heat through the walls.
#include "heat_test_scenes.h"

#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <sphcast/sph/heat/thermal_solver.h>

using namespace sphcast::sph;
using namespace sphcast::sph::heat_test;

namespace
{
  /// Mean temperature ratio (T - T_w)/(T0 - T_w) of a slab of half
  /// thickness a cooled on both faces by h into T_w, Bi = h a/k:
  /// sum_n C_n sin(z_n)/z_n exp(-z_n^2 Fo), z tan z = Bi,
  /// C_n = 4 sin z_n/(2 z_n + sin 2 z_n).
  double
  convective_slab_mean(const double Bi, const double Fo)
  {
    double sum = 0.;
    for (int n = 0; n < 200; ++n)
      {
        const double z =
          bisect([Bi](const double z) { return z * std::tan(z) - Bi; },
                 n * pi + 1e-12,
                 n * pi + 0.5 * pi - 1e-12);
        const double C_n = 4. * std::sin(z) / (2. * z + std::sin(2. * z));
        sum += C_n * std::sin(z) / z * std::exp(-z * z * Fo);
      }
    return sum;
  }

  MeltProperties
  constant_material(const double k)
  {
    MeltProperties m;
    m.name          = "constant";
    m.density       = 2500.;
    m.conductivity  = ThermalPropertyTable(k);
    m.specific_heat = ThermalPropertyTable(1000.);
    return m;
  }

  /// Relative error of the mean temperature excess of a strip of n
  /// particles across 2a = 0.02 m, cooled through htc walls at Bi.
  double
  htc_error(const double Bi, const unsigned int n, const double Fo)
  {
    const double a = 0.01, k = 50., T0 = 900., T_w = 500.;
    const double htc = Bi * k / a, alpha = k / (2500. * 1000.);
    Strip<2>     strip(2. * a, n, 2500.);
    HeatSettings s;
    s.enabled             = true;
    s.initial_temperature = T0;
    s.melt                = constant_material(k);
    s.wall.type           = ThermalWallType::heat_transfer_coefficient;
    s.wall.temperature    = T_w;
    s.wall.heat_transfer_coefficient = htc;
    ThermalSolver<2> solver(s, strip.h);
    solver.initialise(strip.particles);
    run_to(solver, strip.particles, strip.cells, Fo * a * a / alpha);
    double mean = 0., count = 0.;
    for (std::size_t i = 0; i < strip.particles.n_particles(); ++i)
      if (strip.particles.kind[i] == ParticleKind::fluid)
        mean += strip.particles.temperature[i], count += 1.;
    mean /= count;
    const double exact = convective_slab_mean(Bi, Fo);
    // The ledger closes with the heat that went into the walls.
    EXPECT_LT(std::abs(solver.ledger().relative_imbalance()), 1e-12);
    EXPECT_GT(solver.ledger().heat_to_walls, 0.);
    return ((mean - T_w) / (T0 - T_w)) / exact - 1.;
  }
} // namespace



TEST(HeatWalls, HeatTransferCoefficientMatchesConvectiveSlab)
{
  // Resistance-dominated (Bi = 0.1), balanced (Bi = 1) and
  // conduction-dominated (Bi = 10) cooling of a slab through the series
  // pair law, 20 particles across.
  for (const double Bi : {0.1, 1., 10.})
    {
      const double e = htc_error(Bi, 20, 0.5);
      std::printf("htc wall Bi=%.1f n=20 Fo=0.5: mean excess error %.4f\n",
                  Bi,
                  e);
      EXPECT_LT(std::abs(e), 0.02) << "Bi = " << Bi;
    }
}



TEST(HeatWalls, AdiabaticWallsConserveEnergyToRoundOff)
{
  // Non-uniform temperature in an insulated box: the content does not
  // change and the temperature relaxes to the mean.
  Box<2>       box(0.02, 16, 2500.);
  HeatSettings s;
  s.enabled   = true;
  s.melt      = constant_material(50.);
  s.wall.type = ThermalWallType::adiabatic;
  ThermalSolver<2> solver(s, box.h);
  solver.initialise(box.particles);
  for (std::size_t i = 0; i < box.particles.n_particles(); ++i)
    solver.set_temperature(box.particles,
                           i,
                           500. + 4e4 * box.particles.position[i][0]);
  solver.restart_ledger(box.particles);
  const double alpha = 50. / 2.5e6;
  run_to(solver, box.particles, box.cells, 2. * 0.02 * 0.02 / alpha);
  double T_min = 1e300, T_max = -1e300;
  for (std::size_t i = 0; i < box.particles.n_particles(); ++i)
    if (box.particles.kind[i] == ParticleKind::fluid)
      T_min = std::min(T_min, box.particles.temperature[i]),
      T_max = std::max(T_max, box.particles.temperature[i]);
  EXPECT_LT(std::abs(solver.ledger().relative_imbalance()), 1e-12);
  EXPECT_EQ(solver.ledger().heat_to_walls, 0.);
  EXPECT_NEAR(0.5 * (T_min + T_max), 900., 0.5);
  EXPECT_LT(T_max - T_min, 1.);
}
