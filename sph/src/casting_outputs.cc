#include <cmath>
#include <sphcast/sph/casting_outputs.h>

namespace sphcast
{
  namespace sph
  {
    CastingOutputs::CastingOutputs(const double feeding_end_temperature,
                                   const double history_increment)
      : t_feed(feeding_end_temperature)
      , increment(history_increment)
    {}



    void
    CastingOutputs::reserve_ids(const std::uint64_t n_ids)
    {
      if (records.size() < n_ids)
        records.resize(n_ids);
    }



    void
    CastingOutputs::update(const std::uint64_t id,
                           const double        t,
                           const double        dt,
                           const double        T_old,
                           const double        T_new,
                           const double        f_old,
                           const double        f_new,
                           const double        gradient)
    {
      ParticleRecord &rec = records[id];
      // Crossing times interpolated linearly within the step.
      if (std::isnan(rec.mushy_time) && f_new > 0.)
        rec.mushy_time =
          f_old > 0. ? t : t + dt * (0. - f_old) / (f_new - f_old);
      if (std::isnan(rec.solid_time) && f_new >= 1.)
        rec.solid_time =
          f_old >= 1. ? t : t + dt * (1. - f_old) / (f_new - f_old);
      if (std::isnan(rec.feeding_time) && T_old >= t_feed && T_new < t_feed)
        {
          rec.feeding_time = t + dt * (T_old - t_feed) / (T_old - T_new);
          rec.cooling_rate = (T_old - T_new) / dt;
          rec.gradient     = gradient;
          rec.niyama       = gradient / std::sqrt(rec.cooling_rate);
        }
    }



    void
    CastingOutputs::record_solid_fraction(const double time,
                                          const double f_s,
                                          const bool   force)
    {
      if (force || history.empty() ||
          std::abs(f_s - history.back().second) >= increment)
        history.emplace_back(time, f_s);
    }
  } // namespace sph
} // namespace sphcast
