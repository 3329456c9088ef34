#include <algorithm>
#include <cmath>
#include <sphcast/sph/heat/enthalpy_model.h>
#include <stdexcept>

namespace sphcast
{
  namespace sph
  {
    EnthalpyModel::EnthalpyModel(
      const MeltProperties                        &properties,
      const std::optional<SolidificationSettings> &solidification)
      : props(properties)
    {
      if (!props.specific_heat.valid() ||
          !(props.specific_heat.min_value() > 0.))
        throw std::invalid_argument("enthalpy model of '" + props.name +
                                    "': specific heat must be positive");
      if (!props.conductivity.valid() || props.conductivity.min_value() < 0.)
        throw std::invalid_argument("enthalpy model of '" + props.name +
                                    "': conductivity must not be negative");
      if (solidification && solidification->enabled)
        {
          if (!(solidification->latent_heat >= 0.))
            throw std::invalid_argument(
              "solidification: latent heat must not be negative");
          curve.emplace(*solidification);
          latent             = solidification->latent_heat;
          const double t_s   = curve->solidus();
          const double t_l   = curve->liquidus();
          h_solid_at_solidus = sensible_enthalpy(t_s);
          h_above_solidus =
            h_solid_at_solidus +
            latent * (1. - curve->solid_fraction_above_solidus());
          h_liquid_at_liquidus = sensible_enthalpy(t_l) + latent;
        }
    }



    double
    EnthalpyModel::enthalpy(const double T) const
    {
      if (!curve)
        return sensible_enthalpy(T);
      return enthalpy(T, curve->solid_fraction(T));
    }



    ThermalState
    EnthalpyModel::state(const double H) const
    {
      if (!curve)
        return {props.specific_heat.inverse_integral(H), 0.};

      // Solid.
      if (H < h_solid_at_solidus)
        return {props.specific_heat.inverse_integral(H), 1.};
      const double t_s = curve->solidus();
      // Isothermal plateau at the solidus: the enthalpy above the fully
      // solid state is latent heat of the liquid fraction.
      if (H <= h_above_solidus)
        {
          const double f_l =
            latent > 0. ? (H - h_solid_at_solidus) / latent : 1.;
          return {t_s, std::clamp(1. - f_l, 0., 1.)};
        }
      // Liquid.
      if (H >= h_liquid_at_liquidus || curve->is_isothermal())
        return {props.specific_heat.inverse_integral(H - latent), 0.};

      // Mushy zone: H(T) is continuous and strictly increasing on
      // (T_s, T_l); Newton from the linear guess, bisection when Newton
      // leaves the bracket.
      const double t_l = curve->liquidus();
      double       lo  = t_s;
      double       hi  = t_l;
      double       T   = t_s + (t_l - t_s) * (H - h_above_solidus) /
                         (h_liquid_at_liquidus - h_above_solidus);
      for (unsigned int it = 0; it < 100; ++it)
        {
          const double g = enthalpy(T, curve->solid_fraction(T)) - H;
          if (g > 0.)
            hi = T;
          else
            lo = T;
          const double dg =
            specific_heat(T) - latent * curve->solid_fraction_derivative(T);
          double T_new = dg > 0. ? T - g / dg : 0.5 * (lo + hi);
          if (!(T_new > lo && T_new < hi))
            T_new = 0.5 * (lo + hi);
          const bool converged = std::abs(T_new - T) <= 1e-13 * T;
          T                    = T_new;
          if (converged || hi - lo <= 1e-13 * T)
            break;
        }
      return {T, curve->solid_fraction(T)};
    }
  } // namespace sph
} // namespace sphcast
