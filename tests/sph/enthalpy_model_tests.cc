// T(H), solid fraction (lever rule, Scheil, pure metal) and property tables.
#include <cmath>
#include <gtest/gtest.h>
#include <sphcast/sph/heat/enthalpy_model.h>
#include <sphcast/sph/heat/melt_properties.h>
#include <sphcast/sph/heat/thermal_property_table.h>
#include <sphcast/sph/solidification/solidification_curve.h>
#include <stdexcept>

using namespace sphcast::sph;

namespace
{
  constexpr double C = 273.15;

  SolidificationSettings
  a356(const SolidFractionModel model)
  {
    SolidificationSettings s;
    s.enabled                     = true;
    s.solidus_temperature         = 557. + C;
    s.liquidus_temperature        = 613. + C;
    s.latent_heat                 = 3.89e5;
    s.model                       = model;
    s.solvent_melting_temperature = 660.3 + C;
    return s;
  }
} // namespace



TEST(EnthalpyPropertyTable, InterpolationJumpAndExactIntegral)
{
  // c_p = 900 + 0.25 (T - 273.15) on [273.15, 1773.15] (silica sand):
  // the integral from 0 °C is 900 x + 0.125 x^2 with x = T - 273.15.
  const auto sand = MeltProperties::from_library("SilicaSand");
  for (const double x : {0., 13.7, 500., 1499.})
    {
      EXPECT_NEAR(sand.specific_heat.value(C + x), 900. + 0.25 * x, 1e-9);
      EXPECT_NEAR(sand.specific_heat.integral(C + x),
                  900. * x + 0.125 * x * x,
                  1e-7);
      EXPECT_NEAR(sand.specific_heat.inverse_integral(900. * x + 0.125 * x * x),
                  C + x,
                  1e-9);
    }
  // Constant beyond the table.
  EXPECT_DOUBLE_EQ(sand.specific_heat.value(2500.), 900. + 0.25 * 1500.);
  EXPECT_NEAR(sand.specific_heat.integral(C - 10.), -9000., 1e-9);

  // A jump: the upper side by default, blended by weight.
  ThermalPropertyTable k({900., 900.}, {200., 100.});
  EXPECT_DOUBLE_EQ(k.value(900.), 100.);
  EXPECT_DOUBLE_EQ(k.value(900., 0.25), 175.);
  EXPECT_DOUBLE_EQ(k.value(899.), 200.);
  EXPECT_DOUBLE_EQ(k.value(901.), 100.);

  EXPECT_THROW(ThermalPropertyTable({1., 0.}, {1., 1.}), std::invalid_argument);
  EXPECT_THROW(ThermalPropertyTable({1., 1., 1.}, {1., 2., 3.}),
               std::invalid_argument);
  EXPECT_THROW(ThermalPropertyTable({1.}, {1., 2.}), std::invalid_argument);
}



TEST(EnthalpySolidFraction, LeverRuleAndScheilFromMassBalance)
{
  // Linear phase diagram of A356 as set: T_m = 660.3 °C, liquidus 613 °C,
  // solidus 557 °C. Independent check: compositions from the diagram
  // (liquidus slope m, partition coefficient k = C_s/C_l) and the solute
  // balance of each model.
  const double              T_m = 660.3 + C, T_l = 613. + C, T_s = 557. + C;
  const SolidificationCurve lever(a356(SolidFractionModel::lever_rule));
  const SolidificationCurve scheil(a356(SolidFractionModel::scheil));
  const double              k = lever.partition_coefficient();
  EXPECT_NEAR(k, (T_m - T_l) / (T_m - T_s), 1e-15);
  const double m  = -6.6;            // K per wt% (any value works)
  const double C0 = (T_l - T_m) / m; // alloy on the liquidus
  for (double T = T_s + 0.5; T < T_l; T += 3.1)
    {
      const double C_l = (T - T_m) / m;
      const double C_s = k * C_l;
      // Lever rule: C0 = f_s C_s + (1 - f_s) C_l.
      EXPECT_NEAR(lever.solid_fraction(T), (C_l - C0) / (C_l - C_s), 1e-12);
      // Scheil: C_l = C0 (1 - f_s)^(k - 1).
      const double f_l = 1. - scheil.solid_fraction(T);
      EXPECT_NEAR(C0 * std::pow(f_l, k - 1.), C_l, 1e-10 * C_l);
      // Scheil freezes less than equilibrium at the same temperature.
      EXPECT_LE(scheil.solid_fraction(T), lever.solid_fraction(T) + 1e-15);
      // Derivative against a central difference.
      const double d = 1e-4;
      EXPECT_NEAR(lever.solid_fraction_derivative(T),
                  (lever.solid_fraction(T + d) - lever.solid_fraction(T - d)) /
                    (2 * d),
                  1e-7);
      EXPECT_NEAR(
        scheil.solid_fraction_derivative(T),
        (scheil.solid_fraction(T + d) - scheil.solid_fraction(T - d)) / (2 * d),
        1e-7);
    }
  EXPECT_EQ(lever.solid_fraction(T_l), 0.);
  EXPECT_NEAR(lever.solid_fraction(T_s), 1., 1e-14);
  EXPECT_EQ(lever.solid_fraction(T_s - 1e-9), 1.);
  // Scheil's eutectic liquid at the solidus: (1-f_s) =
  // ((T_m-T_s)/(T_m-T_l))^(1/(k-1)).
  EXPECT_NEAR(1. - scheil.solid_fraction_above_solidus(),
              std::pow((T_m - T_s) / (T_m - T_l), 1. / (k - 1.)),
              1e-14);
  EXPECT_GT(1. - scheil.solid_fraction_above_solidus(), 0.1);
}



TEST(EnthalpyModel, RoundTripAndLatentHeatForLeverAndScheil)
{
  const auto props = MeltProperties::from_library("A356");
  for (const auto model :
       {SolidFractionModel::lever_rule, SolidFractionModel::scheil})
    {
      const EnthalpyModel em(props, a356(model));
      double              H_prev = -1e300;
      for (double T = 300. + C; T < 800. + C; T += 0.37)
        {
          const double H = em.enthalpy(T);
          EXPECT_GT(H, H_prev);
          H_prev               = H;
          const ThermalState s = em.state(H);
          EXPECT_NEAR(s.temperature, T, 1e-9) << "T = " << T;
          EXPECT_NEAR(s.solid_fraction,
                      em.solidification_curve().solid_fraction(T),
                      1e-9);
        }
      // Heat released from liquidus to fully solid: latent + sensible.
      const double T_s = 557. + C, T_l = 613. + C;
      const double released = em.enthalpy(T_l) - em.enthalpy(T_s, 1.);
      // c_p is linear 963 -> 1100 J/kgK across the range.
      EXPECT_NEAR(released, 3.89e5 + 0.5 * (963. + 1100.) * (T_l - T_s), 1e-6);
    }
  // Scheil: the eutectic plateau at the solidus is inverted exactly.
  const EnthalpyModel em(props, a356(SolidFractionModel::scheil));
  const double        f_above =
    em.solidification_curve().solid_fraction_above_solidus();
  const double H_bottom = em.enthalpy(557. + C, 1.);
  const double H_top    = em.enthalpy(557. + C, f_above);
  for (const double w : {0., 0.1, 0.5, 0.9, 1.})
    {
      const ThermalState s = em.state(H_bottom + w * (H_top - H_bottom));
      EXPECT_DOUBLE_EQ(s.temperature, 557. + C);
      EXPECT_NEAR(s.solid_fraction, 1. - w * (1. - f_above), 1e-12);
    }
}



TEST(EnthalpyModel, PureMetalPlateauWithoutDivisionByZero)
{
  // Pure aluminium: solidus = liquidus = 660.3 °C, k jumps 211 -> 91 W/mK.
  MeltProperties al;
  al.name         = "Al";
  al.density      = 2380.;
  al.conductivity = ThermalPropertyTable({660.3 + C, 660.3 + C}, {211., 91.});
  al.specific_heat =
    ThermalPropertyTable({660.3 + C, 660.3 + C}, {1180., 1080.});
  SolidificationSettings s;
  s.enabled              = true;
  s.solidus_temperature  = 660.3 + C;
  s.liquidus_temperature = 660.3 + C;
  s.latent_heat          = 3.97e5;
  const EnthalpyModel em(al, s);
  const double        T_m = 660.3 + C;
  const double        H0  = em.enthalpy(T_m, 1.);
  EXPECT_DOUBLE_EQ(em.enthalpy(T_m), H0 + 3.97e5); // liquid at T_m
  for (int k = 0; k <= 20; ++k)
    {
      const double       f_l = k / 20.;
      const ThermalState st  = em.state(H0 + f_l * 3.97e5);
      EXPECT_EQ(st.temperature, T_m);
      EXPECT_NEAR(st.solid_fraction, 1. - f_l, 1e-12);
      // Conductivity of the plateau mixture.
      EXPECT_NEAR(em.conductivity(st), (1. - f_l) * 211. + f_l * 91., 1e-9);
    }
  // Just off the plateau: the sensible branches, continuous.
  EXPECT_NEAR(em.state(H0 - 1180.).temperature, T_m - 1., 1e-9);
  EXPECT_NEAR(em.state(H0 + 3.97e5 + 1080.).temperature, T_m + 1., 1e-9);
  EXPECT_EQ(em.state(H0 - 1180.).solid_fraction, 1.);
  EXPECT_EQ(em.state(H0 + 3.97e5 + 1080.).solid_fraction, 0.);
}



TEST(EnthalpyModel, ContradictorySettingsThrow)
{
  auto s                = a356(SolidFractionModel::lever_rule);
  s.solidus_temperature = 620. + C;
  EXPECT_THROW(SolidificationCurve{s}, std::invalid_argument);
  s                             = a356(SolidFractionModel::lever_rule);
  s.solvent_melting_temperature = 600. + C;
  EXPECT_THROW(SolidificationCurve{s}, std::invalid_argument);
  MeltProperties bad = MeltProperties::from_library("Water");
  bad.specific_heat  = ThermalPropertyTable(0.);
  EXPECT_THROW(EnthalpyModel{bad}, std::invalid_argument);
  EXPECT_THROW(MeltProperties::from_library("Unobtainium"),
               std::invalid_argument);
}
