/**
 * @file
 * The per-particle records of the free surface's history: exposure and
 * front meetings (FreeSurfaceHistory).
 */
#include <cmath>
#include <sphcast/sph/indicators/free_surface_history.h>
#include <stdexcept>

namespace sphcast
{
  namespace sph
  {
    template <int dim>
    void
    FreeSurfaceHistory<dim>::reserve_ids(const std::uint64_t n_ids)
    {
      if (records.size() < n_ids)
        records.resize(n_ids);
    }

    template <int dim>
    void
    FreeSurfaceHistory<dim>::update(const double               time,
                                    const std::vector<Sample> &samples)
    {
      // Trapezoidal exposure: half the interval for the state before, half
      // for the state now; the first sample starts the clock.
      const double half = std::isnan(last_time) ? 0. : 0.5 * (time - last_time);
      for (Record &r : records)
        {
          if (r.at_surface)
            r.exposure += half;
          r.at_surface = false;
        }
      for (const Sample &s : samples)
        {
          if (s.id >= records.size())
            records.resize(s.id + 1);
          Record &r = records[s.id];
          if (s.at_surface)
            {
              r.exposure += half;
              r.at_surface      = true;
              r.open            = true;
              r.ever_at_surface = true;
              r.normal          = s.normal;
              continue;
            }
          if (s.enclosed)
            {
              r.open = false;
              if (s.met && std::isnan(r.meeting_time))
                {
                  r.meeting_time           = time;
                  r.meeting_position       = s.position;
                  r.meeting_temperature    = s.temperature;
                  r.meeting_solid_fraction = s.solid_fraction;
                  r.meeting_exposure       = r.exposure;
                }
            }
        }
      last_time = time;
    }

    template <int dim>
    const typename FreeSurfaceHistory<dim>::Record &
    FreeSurfaceHistory<dim>::record(const std::uint64_t id) const
    {
      return id < records.size() ? records[id] : none;
    }

    template <int dim>
    std::size_t
    FreeSurfaceHistory<dim>::n_records() const
    {
      return records.size();
    }

    template <int dim>
    double
    FreeSurfaceHistory<dim>::last_sample_time() const
    {
      return last_time;
    }

    template <int dim>
    std::size_t
    FreeSurfaceHistory<dim>::n_meetings() const
    {
      std::size_t n = 0;
      for (const Record &r : records)
        n += !std::isnan(r.meeting_time);
      return n;
    }

    // Per record: exposure, meeting time, position (dim), temperature,
    // solid fraction, exposure at the meeting, normal (dim), then the three
    // flags as 0/1.
    template <int dim>
    void
    FreeSurfaceHistory<dim>::save_state(StateArchive      &archive,
                                        const std::string &prefix) const
    {
      constexpr std::size_t w = 8 + 2 * dim;
      std::vector<double>   v;
      v.reserve(w * records.size());
      for (const Record &r : records)
        {
          v.push_back(r.exposure);
          v.push_back(r.meeting_time);
          for (int d = 0; d < dim; ++d)
            v.push_back(r.meeting_position[d]);
          v.push_back(r.meeting_temperature);
          v.push_back(r.meeting_solid_fraction);
          v.push_back(r.meeting_exposure);
          for (int d = 0; d < dim; ++d)
            v.push_back(r.normal[d]);
          v.push_back(r.at_surface);
          v.push_back(r.open);
          v.push_back(r.ever_at_surface);
        }
      archive.put_reals(prefix + "records", std::move(v));
      archive.put_real(prefix + "last_sample_time", last_time);
    }

    template <int dim>
    void
    FreeSurfaceHistory<dim>::load_state(const StateArchive &archive,
                                        const std::string  &prefix)
    {
      constexpr std::size_t      w = 8 + 2 * dim;
      const std::vector<double> &v = archive.reals(prefix + "records");
      if (v.size() % w != 0)
        throw std::runtime_error("the saved free-surface history is damaged");
      records.assign(v.size() / w, Record());
      for (std::size_t i = 0; i < records.size(); ++i)
        {
          const double *x = v.data() + w * i;
          Record       &r = records[i];
          r.exposure      = *x++;
          r.meeting_time  = *x++;
          for (int d = 0; d < dim; ++d)
            r.meeting_position[d] = *x++;
          r.meeting_temperature    = *x++;
          r.meeting_solid_fraction = *x++;
          r.meeting_exposure       = *x++;
          for (int d = 0; d < dim; ++d)
            r.normal[d] = *x++;
          r.at_surface      = *x++ != 0.;
          r.open            = *x++ != 0.;
          r.ever_at_surface = *x++ != 0.;
        }
      last_time = archive.real(prefix + "last_sample_time");
    }

    template class FreeSurfaceHistory<2>;
    template class FreeSurfaceHistory<3>;
  } // namespace sph
} // namespace sphcast
