#ifndef sphcast_sph_solidification_curve_h
#define sphcast_sph_solidification_curve_h

#include <sphcast/sph/heat/heat_settings.h>

namespace sphcast
{
  namespace sph
  {
    /**
     * Equilibrium solid fraction f_s(T) of an alloy on a linear phase
     * diagram: liquidus T_l, solidus T_s and the melting point T_m of the
     * pure solvent, so that the partition coefficient is
     * `k = (T_m - T_l)/(T_m - T_s)`.
     *
     * - Lever rule (complete diffusion in solid and liquid):
     *   `f_s = (T_l - T) / ((1 - k)(T_m - T))`, which reaches 1 exactly at
     *   T_s.
     * - Scheil (1942) (no diffusion in the solid):
     *   `f_s = 1 - ((T_m - T)/(T_m - T_l))^(1/(k-1))`; the liquid that is
     *   left at T_s, `f_e`, freezes isothermally there (the eutectic).
     * - Pure metal (T_s = T_l): f_s jumps from 0 to 1 at the melting point.
     *
     * Isothermal steps (eutectic, pure metal) are plateaux of H(T); the
     * enthalpy model inverts them explicitly, so nothing here divides by
     * `T_l - T_s`.
     */
    class SolidificationCurve
    {
    public:
      /**
       * The curve of @p settings. Throws std::invalid_argument when the
       * solidus exceeds the liquidus, or when the solvent melting point does
       * not lie above the liquidus of an alloy.
       */
      explicit SolidificationCurve(const SolidificationSettings &settings);

      /// Solidus T_s [K].
      double
      solidus() const
      {
        return t_s;
      }

      /// Liquidus T_l [K].
      double
      liquidus() const
      {
        return t_l;
      }

      /// Whether the freezing range is zero (pure metal).
      bool
      is_isothermal() const
      {
        return t_s == t_l;
      }

      /// Partition coefficient k [-] (1 for a pure metal).
      double
      partition_coefficient() const
      {
        return k;
      }

      /**
       * Equilibrium solid fraction at @p T [K] [-]. At T = T_s the value
       * just above the solidus: the top of the isothermal plateau.
       */
      double
      solid_fraction(double T) const;

      /// d f_s/dT at @p T [1/K]; zero outside (T_s, T_l).
      double
      solid_fraction_derivative(double T) const;

      /**
       * Solid fraction just above the solidus [-]: 1 for the lever rule,
       * `1 - f_e` for Scheil, 0 for a pure metal. The rest freezes at T_s.
       */
      double
      solid_fraction_above_solidus() const
      {
        return f_s_above_solidus;
      }

    private:
      SolidFractionModel model;
      double             t_s;
      double             t_l;
      double             t_m;
      double             k;
      double             f_s_above_solidus;
    };
  } // namespace sph
} // namespace sphcast

#endif
