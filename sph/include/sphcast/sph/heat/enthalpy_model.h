#ifndef sphcast_sph_enthalpy_model_h
#define sphcast_sph_enthalpy_model_h

#include <array>
#include <optional>
#include <sphcast/sph/heat/heat_settings.h>
#include <sphcast/sph/heat/melt_properties.h>
#include <sphcast/sph/solidification/solidification_curve.h>

namespace sphcast
{
  namespace sph
  {
    /// Temperature [K] and solid fraction [-] of one particle.
    struct ThermalState
    {
      double temperature;
      double solid_fraction;
    };

    /**
     * The enthalpy–temperature relation of one material,
     * `H(T) = int_{273.15 K}^{T} c_p dT + L (1 - f_s(T))` [J/kg],
     * and its inverse.
     *
     * Enthalpy is the variable SPH integrates, because it is conserved by
     * the pairwise conduction sum whatever the temperature does: latent heat
     * is released between solidus and liquidus without any special case in
     * the time step. The inverse T(H) is exact on each branch:
     * - solid (T < T_s) and liquid (T >= T_l): inversion of the
     *   piecewise-quadratic sensible enthalpy;
     * - isothermal plateau at T_s (pure metal, Scheil eutectic):
     *   `T = T_s`, `f_s` from the enthalpy left in the plateau, so that a
     *   zero freezing range never divides by zero;
     * - mushy zone: safeguarded Newton on the monotone H(T).
     */
    class EnthalpyModel
    {
    public:
      /**
       * Model of @p properties; with solidification when
       * @p solidification is given and enabled. Throws
       * std::invalid_argument for a c_p table with a non-positive value or
       * contradictory solidification settings.
       */
      explicit EnthalpyModel(
        const MeltProperties                        &properties,
        const std::optional<SolidificationSettings> &solidification = {});

      /// Whether this material solidifies (releases latent heat).
      bool
      solidifies() const
      {
        return curve.has_value();
      }

      /// The solidification curve; only when solidifies().
      const SolidificationCurve &
      solidification_curve() const
      {
        return *curve;
      }

      /// Latent heat L [J/kg] (0 without solidification).
      double
      latent_heat() const
      {
        return latent;
      }

      /// Sensible enthalpy from 0 °C [J/kg].
      double
      sensible_enthalpy(const double T) const
      {
        return props.specific_heat.integral(T);
      }

      /**
       * Enthalpy at @p T [K] in equilibrium [J/kg]; at a plateau
       * temperature the top of the plateau (still liquid).
       */
      double
      enthalpy(double T) const;

      /// Enthalpy at @p T [K] and solid fraction @p f_s [J/kg].
      double
      enthalpy(const double T, const double f_s) const
      {
        return sensible_enthalpy(T) + latent * (1. - f_s);
      }

      /// Temperature and solid fraction at enthalpy @p H [J/kg].
      ThermalState
      state(double H) const;

      /**
       * The enthalpies [J/kg] where T(H) has a kink (only when
       * solidifies()): fully solid at the solidus, the top of the plateau
       * at the solidus (equal to the first without one), liquid at the
       * liquidus. A Newton iteration on H stops at these rather than
       * across them, where the slope it used no longer holds.
       */
      std::array<double, 3>
      kinks() const
      {
        return {{h_solid_at_solidus, h_above_solidus, h_liquid_at_liquidus}};
      }

      /// Conductivity k [W/(m K)] in @p s (mixture at a plateau).
      double
      conductivity(const ThermalState &s) const
      {
        return props.conductivity.value(s.temperature, 1. - s.solid_fraction);
      }

      /// Specific heat c_p [J/(kg K)] at @p T [K].
      double
      specific_heat(const double T) const
      {
        return props.specific_heat.value(T);
      }

      /// Liquid viscosity mu(T) [Pa s] at @p T [K] (0 when not tabulated).
      double
      liquid_viscosity(const double T) const
      {
        return props.viscosity.valid() ? props.viscosity.value(T) : 0.;
      }

      /// The properties.
      const MeltProperties &
      properties() const
      {
        return props;
      }

    private:
      MeltProperties                     props;
      std::optional<SolidificationCurve> curve;
      double                             latent = 0.;
      /// H at T_s fully solid, at T_s^+ (top of plateau) and at T_l [J/kg].
      double h_solid_at_solidus   = 0.;
      double h_above_solidus      = 0.;
      double h_liquid_at_liquidus = 0.;
    };
  } // namespace sph
} // namespace sphcast

#endif
