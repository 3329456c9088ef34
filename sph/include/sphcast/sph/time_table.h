#ifndef sphcast_sph_time_table_h
#define sphcast_sph_time_table_h

#include <algorithm>
#include <sphcast/sph/scene_settings.h>

namespace sphcast
{
  namespace sph
  {
    /**
     * Value of a piecewise-linear (time, value) table at @p t, constant
     * before the first and after the last entry; 0 for an empty table.
     * Times must ascend (checked where tables are read).
     */
    inline double
    table_value(const TimeTable &table, const double t)
    {
      if (table.empty())
        return 0.;
      if (t <= table.front().first)
        return table.front().second;
      if (t >= table.back().first)
        return table.back().second;
      const auto   hi = std::upper_bound(table.begin(),
                                       table.end(),
                                       t,
                                       [](const double a, const auto &e) {
                                         return a < e.first;
                                       });
      const auto   lo = hi - 1;
      const double s  = (t - lo->first) / (hi->first - lo->first);
      return lo->second + s * (hi->second - lo->second);
    }

    /// Time derivative of table_value() at @p t [value/s] (one-sided at
    /// breakpoints: the slope of the segment that starts there).
    inline double
    table_slope(const TimeTable &table, const double t)
    {
      if (table.size() < 2 || t < table.front().first ||
          t >= table.back().first)
        return 0.;
      const auto hi = std::upper_bound(table.begin(),
                                       table.end(),
                                       t,
                                       [](const double a, const auto &e) {
                                         return a < e.first;
                                       });
      const auto lo = hi - 1;
      return (hi->second - lo->second) / (hi->first - lo->first);
    }

    /// Largest |value| of a table.
    inline double
    table_max_abs(const TimeTable &table)
    {
      double m = 0.;
      for (const auto &e : table)
        m = std::max(m, std::abs(e.second));
      return m;
    }
  } // namespace sph
} // namespace sphcast

#endif
