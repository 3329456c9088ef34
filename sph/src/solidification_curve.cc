#include <algorithm>
#include <cmath>
#include <sphcast/sph/solidification/solidification_curve.h>
#include <stdexcept>

namespace sphcast
{
  namespace sph
  {
    SolidificationCurve::SolidificationCurve(
      const SolidificationSettings &settings)
      : model(settings.model)
      , t_s(settings.solidus_temperature)
      , t_l(settings.liquidus_temperature)
      , t_m(settings.solvent_melting_temperature)
      , k(1.)
      , f_s_above_solidus(0.)
    {
      if (!(t_s <= t_l))
        throw std::invalid_argument(
          "solidification: the solidus must not exceed the liquidus");
      if (t_s < t_l)
        {
          if (!(t_m > t_l))
            throw std::invalid_argument(
              "solidification: the solvent melting point must lie above the "
              "liquidus");
          k = (t_m - t_l) / (t_m - t_s);
          if (model == SolidFractionModel::lever_rule)
            f_s_above_solidus = 1.;
          else
            f_s_above_solidus =
              1. - std::pow((t_m - t_s) / (t_m - t_l), 1. / (k - 1.));
        }
    }



    double
    SolidificationCurve::solid_fraction(const double T) const
    {
      if (T < t_s)
        return 1.;
      if (T >= t_l)
        return 0.;
      // t_s <= T < t_l, so the range is not zero here.
      double f;
      if (model == SolidFractionModel::lever_rule)
        f = (t_l - T) / ((1. - k) * (t_m - T));
      else
        f = 1. - std::pow((t_m - T) / (t_m - t_l), 1. / (k - 1.));
      return std::clamp(f, 0., 1.);
    }



    double
    SolidificationCurve::solid_fraction_derivative(const double T) const
    {
      if (!(T > t_s && T < t_l))
        return 0.;
      if (model == SolidFractionModel::lever_rule)
        return -(t_m - t_l) / ((1. - k) * (t_m - T) * (t_m - T));
      const double p = 1. / (k - 1.);
      const double u = (t_m - T) / (t_m - t_l);
      return p * std::pow(u, p - 1.) / (t_m - t_l);
    }
  } // namespace sph
} // namespace sphcast
