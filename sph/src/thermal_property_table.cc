#include <algorithm>
#include <cmath>
#include <sphcast/sph/heat/thermal_property_table.h>
#include <stdexcept>

namespace sphcast
{
  namespace sph
  {
    ThermalPropertyTable::ThermalPropertyTable(const double value)
      : ThermalPropertyTable(std::vector<double>{reference_temperature},
                             std::vector<double>{value})
    {}



    ThermalPropertyTable::ThermalPropertyTable(
      const std::vector<double> &temperatures,
      const std::vector<double> &values)
      : t(temperatures)
      , v(values)
    {
      if (t.empty() || t.size() != v.size())
        throw std::invalid_argument(
          "property table: temperatures and values must be non-empty and of "
          "equal length");
      for (std::size_t k = 0; k < t.size(); ++k)
        {
          if (!std::isfinite(t[k]) || !std::isfinite(v[k]))
            throw std::invalid_argument("property table: non-finite entry");
          if (k > 0 && t[k] < t[k - 1])
            throw std::invalid_argument(
              "property table: temperatures must not decrease");
          if (k > 1 && t[k] == t[k - 2])
            throw std::invalid_argument(
              "property table: a temperature may appear at most twice");
        }
      cumulative.assign(t.size(), 0.);
      for (std::size_t k = 1; k < t.size(); ++k)
        cumulative[k] =
          cumulative[k - 1] + 0.5 * (t[k] - t[k - 1]) * (v[k] + v[k - 1]);
      reference_offset = integral_from_first(reference_temperature);
    }



    double
    ThermalPropertyTable::value(const double T) const
    {
      return value(T, 1.);
    }



    double
    ThermalPropertyTable::value(const double T, const double upper_weight) const
    {
      if (T <= t.front())
        {
          // A jump at the first point still blends.
          if (t.size() > 1 && t[1] == t[0] && T == t[0])
            return (1. - upper_weight) * v[0] + upper_weight * v[1];
          return v.front();
        }
      if (T >= t.back())
        {
          const std::size_t n = t.size();
          if (n > 1 && t[n - 2] == t[n - 1] && T == t.back())
            return (1. - upper_weight) * v[n - 2] + upper_weight * v[n - 1];
          return v.back();
        }
      // First point strictly above T: T lies in [t[k-1], t[k]).
      const std::size_t k = std::upper_bound(t.begin(), t.end(), T) - t.begin();
      if (k >= 2 && t[k - 1] == T && t[k - 2] == T)
        return (1. - upper_weight) * v[k - 2] + upper_weight * v[k - 1];
      const double s = (T - t[k - 1]) / (t[k] - t[k - 1]);
      return v[k - 1] + s * (v[k] - v[k - 1]);
    }



    double
    ThermalPropertyTable::integral_from_first(const double T) const
    {
      if (T <= t.front())
        return (T - t.front()) * v.front();
      if (T >= t.back())
        return cumulative.back() + (T - t.back()) * v.back();
      const std::size_t k = std::upper_bound(t.begin(), t.end(), T) - t.begin();
      const double      vt = value(T);
      return cumulative[k - 1] + 0.5 * (T - t[k - 1]) * (v[k - 1] + vt);
    }



    double
    ThermalPropertyTable::integral(const double T) const
    {
      return integral_from_first(T) - reference_offset;
    }



    double
    ThermalPropertyTable::inverse_integral(const double target) const
    {
      const double I = target + reference_offset;
      if (I <= 0.)
        return t.front() + I / v.front();
      if (I >= cumulative.back())
        return t.back() + (I - cumulative.back()) / v.back();
      // Segment [t[k-1], t[k]] with cumulative[k-1] <= I < cumulative[k];
      // a jump has zero width and equal cumulative values, so it is skipped.
      const std::size_t k =
        std::upper_bound(cumulative.begin(), cumulative.end(), I) -
        cumulative.begin();
      const double dI    = I - cumulative[k - 1];
      const double width = t[k] - t[k - 1];
      const double slope = (v[k] - v[k - 1]) / width;
      // 0.5 slope x^2 + v x = dI, in the form without cancellation.
      const double disc = std::max(v[k - 1] * v[k - 1] + 2. * slope * dI, 0.);
      const double x    = 2. * dI / (v[k - 1] + std::sqrt(disc));
      return t[k - 1] + std::min(x, width);
    }



    double
    ThermalPropertyTable::min_value() const
    {
      return *std::min_element(v.begin(), v.end());
    }



    double
    ThermalPropertyTable::max_value() const
    {
      return *std::max_element(v.begin(), v.end());
    }
  } // namespace sph
} // namespace sphcast
