#ifndef sphcast_sph_casting_outputs_h
#define sphcast_sph_casting_outputs_h

#include <cmath>
#include <cstdint>
#include <limits>
#include <sphcast/common/state_archive.h>
#include <string>
#include <utility>
#include <vector>

namespace sphcast
{
  namespace sph
  {
    /**
     * What a foundry engineer reads off a solidification simulation, per
     * particle and for the whole casting.
     *
     * Per particle, indexed by the particle id (which survives reordering
     * and removal): the time it first became mushy (f_s > 0) and fully solid
     * (f_s = 1), hence the local solidification time; at the end of feeding
     * (the temperature `T_s + fraction (T_l - T_s)` of Carlson & Beckermann
     * 2009), the cooling rate -dT/dt [K/s], the temperature gradient |G|
     * [K/m] and the Niyama criterion `G / sqrt(-dT/dt)` [K^0.5 s^0.5 / m]
     * (divide by 1000 for the customary °C^0.5 s^0.5/mm; low values, below
     * about 1 °C^0.5 s^0.5/mm in steel, mark shrinkage porosity). Crossing
     * times are interpolated linearly within the step. Unset values are NaN.
     *
     * Globally, the mass-weighted mean solid fraction of the melt against
     * time, sampled whenever it changed by more than a set amount.
     */
    class CastingOutputs
    {
    public:
      /// The outputs of one particle. Times [s], NaN until reached.
      struct ParticleRecord
      {
        double mushy_time   = std::numeric_limits<double>::quiet_NaN();
        double solid_time   = std::numeric_limits<double>::quiet_NaN();
        double feeding_time = std::numeric_limits<double>::quiet_NaN();
        /// -dT/dt at the end of feeding [K/s].
        double cooling_rate = std::numeric_limits<double>::quiet_NaN();
        /// |grad T| at the end of feeding [K/m].
        double gradient = std::numeric_limits<double>::quiet_NaN();
        /// G/sqrt(-dT/dt) [K^0.5 s^0.5/m].
        double niyama = std::numeric_limits<double>::quiet_NaN();

        /// Local solidification time `solid_time - mushy_time` [s].
        double
        local_solidification_time() const
        {
          return solid_time - mushy_time;
        }
      };

      /**
       * Outputs with the end of feeding at @p feeding_end_temperature [K];
       * the history records the mean solid fraction whenever it moved by
       * @p history_increment [-].
       */
      explicit CastingOutputs(double feeding_end_temperature = 0.,
                              double history_increment       = 1e-3);

      /// Make room for particle ids below @p n_ids. Not thread safe.
      void
      reserve_ids(std::uint64_t n_ids);

      /**
       * Account one step of the particle @p id from @p t [s] to `t + dt`:
       * temperature @p T_old -> @p T_new [K], solid fraction @p f_old ->
       * @p f_new [-], @p gradient |grad T| at the start of the step [K/m]
       * (NaN when not computed). Thread safe for distinct ids once
       * reserve_ids() covers them.
       */
      void
      update(std::uint64_t id,
             double        t,
             double        dt,
             double        T_old,
             double        T_new,
             double        f_old,
             double        f_new,
             double        gradient);

      /// Whether the particle @p id still needs its gradient (has not yet
      /// passed the end of feeding).
      bool
      wants_gradient(const std::uint64_t id) const
      {
        return id >= records.size() || std::isnan(records[id].feeding_time);
      }

      /// Record the mean solid fraction @p f_s [-] at @p time [s] if it
      /// moved by the history increment (or @p force).
      void
      record_solid_fraction(double time, double f_s, bool force = false);

      /// The record of particle @p id.
      const ParticleRecord &
      record(std::uint64_t id) const
      {
        return records[id];
      }

      /// Number of ids with records.
      std::size_t
      n_records() const
      {
        return records.size();
      }

      /// (time [s], mean solid fraction [-]) samples.
      const std::vector<std::pair<double, double>> &
      solid_fraction_history() const
      {
        return history;
      }

      /// End-of-feeding temperature [K].
      double
      feeding_end_temperature() const
      {
        return t_feed;
      }

      /// Store the records and the history under @p prefix (ends in '/').
      void
      save_state(StateArchive &archive, const std::string &prefix) const;

      /// Restore what save_state() stored under @p prefix.
      void
      load_state(const StateArchive &archive, const std::string &prefix);

    private:
      double                                 t_feed;
      double                                 increment;
      std::vector<ParticleRecord>            records;
      std::vector<std::pair<double, double>> history;
    };
  } // namespace sph
} // namespace sphcast

#endif
