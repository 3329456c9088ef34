// Solidification in closed and hard scenes: energy conservation to
// round-off, a copper chill against A356, a 1 K freezing range; coherency
// freezing without an energy jump; mushy viscosity; casting outputs.
#include "heat_test_scenes.h"

#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <sphcast/sph/heat/heat_conduction_cleary1999.h>
#include <sphcast/sph/heat/thermal_solver.h>
#include <sphcast/sph/solidification/casting_outputs.h>
#include <sphcast/sph/solidification/solidification_coherency.h>
#include <sphcast/sph/solidification/solidification_viscosity_krieger1959.h>

using namespace sphcast::sph;
using namespace sphcast::sph::heat_test;

namespace
{
  constexpr double C = 273.15;

  /// Checks every particle for finite T, f_s in [0, 1].
  template <int dim>
  void
  expect_sane(const Particles<dim> &p)
  {
    for (std::size_t i = 0; i < p.n_particles(); ++i)
      {
        ASSERT_TRUE(std::isfinite(p.temperature[i])) << i;
        ASSERT_TRUE(std::isfinite(p.enthalpy[i])) << i;
        ASSERT_GE(p.solid_fraction[i], 0.) << i;
        ASSERT_LE(p.solid_fraction[i], 1.) << i;
      }
  }
} // namespace



TEST(SolidificationEnergy, InsulatedBoxConservesEnergyToRoundOff)
{
  // Half the box hot liquid, half cold solid A356, adiabatic walls: part
  // melts, part freezes (Scheil, with its eutectic plateau), particles
  // freeze at coherency; sum m H must not move.
  for (const auto model :
       {SolidFractionModel::lever_rule, SolidFractionModel::scheil})
    {
      Box<2>       box(0.02, 20, 2400.);
      HeatSettings s = a356_settings(model);
      s.wall.type    = ThermalWallType::adiabatic;
      ThermalSolver<2> solver(s, box.h);
      solver.initialise(box.particles);
      for (std::size_t i = 0; i < box.particles.n_particles(); ++i)
        if (box.particles.position[i][0] < 0.01)
          solver.set_temperature(box.particles, i, 450. + C);
      solver.restart_ledger(box.particles);
      const double E0 = solver.ledger().content;
      run_to(solver, box.particles, box.cells, 2.0);
      expect_sane(box.particles);
      double E = 0.;
      for (std::size_t i = 0; i < box.particles.n_particles(); ++i)
        if (box.particles.kind[i] != ParticleKind::wall)
          E += box.particles.mass[i] * box.particles.enthalpy[i];
      std::printf(
        "insulated box (%s): relative energy change %.3e, mean f_s %.3f\n",
        model == SolidFractionModel::scheil ? "Scheil" : "lever",
        (E - E0) / E0,
        solver.mean_solid_fraction(box.particles));
      EXPECT_LT(std::abs(E - E0) / E0, 1e-12);
      EXPECT_LT(std::abs(solver.ledger().relative_imbalance()), 1e-12);
      // Something did solidify and melt.
      EXPECT_GT(solver.mean_solid_fraction(box.particles), 0.3);
      EXPECT_LT(solver.mean_solid_fraction(box.particles), 0.99);
      EXPECT_GT(solver.n_frozen(), 0u);
    }
}



TEST(SolidificationHardCases, CopperChillAgainstA356)
{
  // A356 at 680 °C against a copper chill (k = 390 W/mK) at 25 °C, two
  // conducting SPH materials, insulated outside. Sharp, stiff, fast:
  // solidification at the chill face within the first steps. The scene is
  // sph::reference::copper_chill_against_a356 (shared with `sphcast bench`).
  const auto f = copper_chill_against_a356(3.0);
  ASSERT_TRUE(f.sane);
  // Maximum principle: nothing leaves the initial range by more than 0.5 K.
  EXPECT_GT(f.T_lo, 25. + C - 0.5);
  EXPECT_LT(f.T_hi, 680. + C + 0.5);
  EXPECT_LT(std::abs(f.ledger), 1e-12);
  // The melt next to the chill has frozen.
  EXPECT_EQ(f.f_near, 1.);
  std::printf("copper chill: T range [%.2f, %.2f] K, mean f_s %.3f\n",
              f.T_lo,
              f.T_hi,
              f.mean_solid_fraction);
}



TEST(SolidificationHardCases, OneKelvinFreezingRangeDoesNotOscillate)
{
  // Alloy with T_l - T_s = 1 K, cooled from one side. The exact
  // temperature of every point falls monotonically in time; the enthalpy
  // method must not overshoot by more than 0.5 K. The scene is
  // sph::reference::narrow_freezing_range (shared with `sphcast bench`).
  for (const auto model :
       {SolidFractionModel::lever_rule, SolidFractionModel::scheil})
    {
      const auto f = narrow_freezing_range(model, 20.0);
      std::printf(
        "1 K freezing range (%s): largest rise %.3e K, mean f_s %.3f\n",
        model == SolidFractionModel::scheil ? "Scheil" : "lever",
        f.overshoot,
        f.mean_solid_fraction);
      ASSERT_TRUE(f.sane);
      EXPECT_LT(f.overshoot, 0.5);
      EXPECT_GT(f.mean_solid_fraction, 0.1);
    }
}



TEST(SolidificationFlow, CoherencyFreezesWithoutEnergyJump)
{
  Particles<2> p;
  p.heat_enabled           = true;
  p.solidification_enabled = true;
  Vec<2> v;
  v[0] = 3.;
  v[1] = -4.;
  p.add(Vec<2>(), v, 2400., 0.1, ParticleKind::fluid, 0, 8e5, 880.);
  p.add(Vec<2>(), v, 2400., 0.1, ParticleKind::fluid, 0, 9e5, 890.);
  p.add(Vec<2>(), Vec<2>(), 2400., 0.1, ParticleKind::frozen, 0, 9.5e5, 895.);
  p.solid_fraction = {0.61, 0.59, 0.5};
  SolidificationSettings s;
  s.enabled               = true;
  s.coherency_fraction    = 0.6;
  s.remelt_hysteresis     = 0.05;
  const auto            H = p.enthalpy, T = p.temperature;
  const CoherencyChange c = update_coherency(p, s);
  EXPECT_EQ(c.n_frozen, 1u);
  EXPECT_EQ(c.n_remelted, 1u);
  EXPECT_DOUBLE_EQ(c.kinetic_energy_removed, 0.5 * 0.1 * 25.);
  EXPECT_EQ(p.kind[0], ParticleKind::frozen);
  EXPECT_EQ(norm(p.velocity[0]), 0.);
  EXPECT_EQ(p.kind[1], ParticleKind::fluid);
  EXPECT_EQ(p.kind[2], ParticleKind::fluid);
  // Thermal state bit for bit unchanged.
  EXPECT_EQ(p.enthalpy, H);
  EXPECT_EQ(p.temperature, T);
}



TEST(SolidificationFlow, KriegerDoughertyViscosity)
{
  // Einstein's dilute limit mu_l (1 + 2.5 f_s), and the closed form.
  const double mu = 1.3e-3;
  EXPECT_DOUBLE_EQ(mushy_viscosity_krieger1959(mu, 0., 0.64, 2.5, 1e4), mu);
  EXPECT_NEAR(mushy_viscosity_krieger1959(mu, 1e-4, 0.64, 2.5, 1e4) / mu,
              1. + 2.5e-4,
              1e-7);
  EXPECT_NEAR(mushy_viscosity_krieger1959(mu, 0.3, 0.64, 2.5, 1e4) / mu,
              std::pow(1. - 0.3 / 0.64, -1.6),
              1e-12);
  EXPECT_DOUBLE_EQ(mushy_viscosity_krieger1959(mu, 0.64, 0.64, 2.5, 1e4) / mu,
                   1e4);
  EXPECT_DOUBLE_EQ(mushy_viscosity_krieger1959(mu, 0.6399999, 0.64, 2.5, 1e4) /
                     mu,
                   1e4);
  SolidificationSettings s;
  s.enabled         = true;
  s.viscosity_model = MushyViscosityModel::none;
  EXPECT_EQ(mushy_viscosity(s, mu, 0.5), mu);
}



TEST(CastingOutputs, CrossingTimesCoolingRateAndNiyama)
{
  // T falls 2 K per 0.1 s step; the end of feeding is 605 K.
  CastingOutputs out(605.);
  out.reserve_ids(1);
  const double G = 1500.;
  double       T = 611., f = 0., t = 0.;
  for (int k = 0; k < 10; ++k)
    {
      const double T_new = T - 2., f_new = std::min(1., f + 0.25);
      out.update(0, t, 0.1, T, T_new, f, f_new, G);
      T = T_new, f = f_new, t += 0.1;
    }
  const auto &r = out.record(0);
  EXPECT_NEAR(r.mushy_time, 0., 1e-15);
  EXPECT_NEAR(r.solid_time, 0.4, 1e-12);   // f_s reaches 1 after 4 steps
  EXPECT_NEAR(r.feeding_time, 0.3, 1e-12); // 611 - 20 t = 605
  EXPECT_NEAR(r.cooling_rate, 20., 1e-12);
  EXPECT_NEAR(r.niyama, G / std::sqrt(20.), 1e-9);
  EXPECT_NEAR(r.local_solidification_time(), 0.4, 1e-12);
  EXPECT_FALSE(out.wants_gradient(0));
}



TEST(CastingOutputs, CorrectedGradientIsExactForLinearField)
{
  Box<2>       box(0.01, 12, 2400.);
  HeatSettings s;
  s.enabled = true;
  ThermalSolver<2> solver(s, box.h);
  solver.initialise(box.particles);
  const auto              &p = box.particles;
  std::vector<ThermalRole> role(p.n_particles());
  for (std::size_t i = 0; i < p.n_particles(); ++i)
    {
      role[i] = solver.role(p, i);
      box.particles.temperature[i] =
        800. + 3e3 * p.position[i][0] - 1e3 * p.position[i][1];
    }
  std::vector<double> k(p.n_particles(), 90.), phi(p.n_particles()), q, qw;
  for (std::size_t i = 0; i < p.n_particles(); ++i)
    phi[i] = 90. * p.temperature[i];
  std::vector<std::uint8_t>   want(p.n_particles(), 1);
  std::vector<Vec<2>>         grad;
  HeatConductionCleary1999<2> op(box.h,
                                 ThermalKernel::cubic_spline_monaghan1992);
  op.compute(p,
             box.cells,
             role,
             k,
             phi,
             std::vector<double>(256, 0.),
             want,
             q,
             qw,
             grad);
  for (std::size_t i = 0; i < p.n_particles(); ++i)
    if (p.kind[i] == ParticleKind::fluid)
      {
        EXPECT_NEAR(grad[i][0], 3e3, 1e-7);
        EXPECT_NEAR(grad[i][1], -1e3, 1e-7);
      }
}



TEST(CastingOutputs, StefanSolidificationTimesMatchFrontPassage)
{
  // Pure metal, one-phase Stefan (St = 0.5): the front passes x at
  // t = (x / (2 lambda))^2 / alpha. A particle is fully solid when the
  // front has passed its whole volume, x + dp/2. (It turns mushy earlier,
  // when the particle two spacings behind it is solid and colder than T_m
  // inside its kernel: the SPH front is smeared over the support, so a
  // pure metal shows a local solidification time of about two spacings of
  // front travel instead of zero.)
  const double T_m = 933.47, T_w = T_m - 100., l = 0.05, St = 0.5;
  const double k = 100., rho = 2500., c = 1000., alpha = k / (rho * c);
  Strip<2>     strip(l, 25, rho);
  HeatSettings s;
  s.enabled                             = true;
  s.initial_temperature                 = T_m;
  s.melt.density                        = rho;
  s.melt.conductivity                   = ThermalPropertyTable(k);
  s.melt.specific_heat                  = ThermalPropertyTable(c);
  s.wall.type                           = ThermalWallType::fixed_temperature;
  s.wall.temperature                    = T_w;
  s.solidification.enabled              = true;
  s.solidification.solidus_temperature  = T_m;
  s.solidification.liquidus_temperature = T_m;
  s.solidification.latent_heat          = c * (T_m - T_w) / St;
  s.solidification.freeze_at_coherency  = false;
  for (std::size_t i = 0; i < strip.particles.n_particles(); ++i)
    if (strip.particles.position[i][0] > l)
      strip.particles.material[i] = 3;
  ThermalSolver<2> solver(s, strip.h);
  solver.set_wall_type(3, ThermalWallType::adiabatic, 0.);
  solver.initialise(strip.particles);
  const double lambda = stefan_lambda(St);
  run_to(solver,
         strip.particles,
         strip.cells,
         std::pow(0.6 * l / (2 * lambda), 2) / alpha);
  double worst = 0.;
  for (std::size_t i = 0; i < strip.particles.n_particles(); ++i)
    {
      const double x = strip.particles.position[i][0];
      if (strip.particles.kind[i] != ParticleKind::fluid || x < 0.2 * l ||
          x > 0.5 * l)
        continue;
      const auto  &r = solver.casting_outputs().record(strip.particles.id[i]);
      const double t_exact = std::pow(x / (2 * lambda), 2) / alpha;
      const double t_edge =
        std::pow((x + 0.5 * strip.dp) / (2 * lambda), 2) / alpha;
      worst = std::max(worst, std::abs(r.solid_time / t_edge - 1.));
      EXPECT_LT(r.mushy_time, t_exact);
      EXPECT_GT(r.solid_time, t_exact);
      EXPECT_TRUE(std::isfinite(r.niyama));
    }
  std::printf("Stefan solidification times: worst relative error %.4f\n",
              worst);
  EXPECT_LT(worst, 0.02);
  // Solid fraction history: rising from 0 to the final mean.
  const auto &hist = solver.casting_outputs().solid_fraction_history();
  ASSERT_GE(hist.size(), 10u);
  for (std::size_t k = 1; k < hist.size(); ++k)
    EXPECT_GE(hist[k].second, hist[k - 1].second - 1e-12);
}
