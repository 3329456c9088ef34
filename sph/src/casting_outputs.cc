#include <cmath>
#include <sphcast/sph/solidification/casting_outputs.h>
#include <stdexcept>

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



    void
    CastingOutputs::save_state(StateArchive      &archive,
                               const std::string &prefix) const
    {
      std::vector<double> r;
      r.reserve(6 * records.size());
      for (const ParticleRecord &rec : records)
        for (const double v : {rec.mushy_time,
                               rec.solid_time,
                               rec.feeding_time,
                               rec.cooling_rate,
                               rec.gradient,
                               rec.niyama})
          r.push_back(v);
      archive.put_reals(prefix + "records", std::move(r));
      std::vector<double> h;
      h.reserve(2 * history.size());
      for (const auto &[t, f] : history)
        {
          h.push_back(t);
          h.push_back(f);
        }
      archive.put_reals(prefix + "solid_fraction_history", std::move(h));
    }



    void
    CastingOutputs::load_state(const StateArchive &archive,
                               const std::string  &prefix)
    {
      const std::vector<double> &r = archive.reals(prefix + "records");
      const std::vector<double> &h =
        archive.reals(prefix + "solid_fraction_history");
      if (r.size() % 6 != 0 || h.size() % 2 != 0)
        throw std::runtime_error("the saved casting outputs are damaged");
      records.assign(r.size() / 6, ParticleRecord());
      for (std::size_t i = 0; i < records.size(); ++i)
        {
          ParticleRecord &rec = records[i];
          rec.mushy_time      = r[6 * i];
          rec.solid_time      = r[6 * i + 1];
          rec.feeding_time    = r[6 * i + 2];
          rec.cooling_rate    = r[6 * i + 3];
          rec.gradient        = r[6 * i + 4];
          rec.niyama          = r[6 * i + 5];
        }
      history.resize(h.size() / 2);
      for (std::size_t i = 0; i < history.size(); ++i)
        history[i] = {h[2 * i], h[2 * i + 1]};
    }
  } // namespace sph
} // namespace sphcast
