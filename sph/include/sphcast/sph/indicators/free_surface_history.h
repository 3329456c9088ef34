#ifndef sphcast_sph_free_surface_history_h
#define sphcast_sph_free_surface_history_h

#include <cstdint>
#include <limits>
#include <sphcast/common/state_archive.h>
#include <sphcast/sph/vec.h>
#include <string>
#include <vector>

namespace sphcast
{
  namespace sph
  {
    /**
     * What the free surface of a fill did to each particle of melt: the
     * indicators of oxide films, entrapped air and cold shuts
     * (docs/model.md, "Indicators of the fill and of the die").
     *
     * Per particle, indexed by its id, from samples of the free surface
     * taken while the melt flows:
     *  - the *surface exposure*, the time the particle spent at the free
     *    surface [s], trapezoidal over the samples: the age of the oxide
     *    skin it carries (Campbell's bifilm);
     *  - its *front meeting*: the first sample at which the particle, open
     *    to the air since it was last at the free surface, was enclosed by
     *    melt (no particle at the free surface within the kernel support)
     *    while melt that had itself been at the free surface with an
     *    opposed normal lies ahead of it. Two fronts met there: a fold, a
     *    splash falling back, two streams joining. The air and the oxide of
     *    both surfaces may be enclosed at that place (entrapped-air risk),
     *    and where the fronts were already cool or mushy they may not fuse
     *    (cold-shut risk): the meeting keeps the time, place, temperature
     *    and solid fraction.
     * A surface that reaches a wall closes against the wall, not against
     * an opposed front, and records no meeting.
     *
     * The class keeps the records; Simulation classifies the particles
     * (their free-surface state and normal, by a kernel sum it owns) and
     * hands each sample to update().
     */
    template <int dim>
    class FreeSurfaceHistory
    {
    public:
      /// One particle's history. Times [s]; NaN where it has not happened.
      struct Record
      {
        /// Time at the free surface so far [s].
        double exposure = 0.;
        /// First meeting of fronts that enclosed it [s].
        double meeting_time = std::numeric_limits<double>::quiet_NaN();
        /// Where it was then [m].
        Vec<dim> meeting_position;
        /// Its temperature then [K]; NaN without heat.
        double meeting_temperature = std::numeric_limits<double>::quiet_NaN();
        /// Its solid fraction then [-]; NaN without solidification.
        double meeting_solid_fraction =
          std::numeric_limits<double>::quiet_NaN();
        /// Its time at the free surface until then [s]: the age of the
        /// film folded in.
        double meeting_exposure = std::numeric_limits<double>::quiet_NaN();
        /// Outward unit normal at its last sample at the free surface.
        Vec<dim> normal;
        /// At the free surface at the last sample.
        bool at_surface = false;
        /// Has been at the free surface and not enclosed since.
        bool open = false;
        /// Has been at the free surface at some sample (normal is set).
        bool ever_at_surface = false;
      };

      /// The sampled state of one particle (Simulation's classification).
      struct Sample
      {
        std::uint64_t id;
        /// At the free surface now.
        bool at_surface;
        /// Outward unit normal (meaningful when at_surface).
        Vec<dim> normal;
        /// Open before and now no particle at the free surface within the
        /// support: enclosed at this sample.
        bool enclosed;
        /// Enclosed with an opposed front ahead: a meeting.
        bool     met;
        Vec<dim> position;
        /// [K], NaN without heat.
        double temperature;
        /// [-], NaN without solidification.
        double solid_fraction;
      };

      /// Make room for particles with ids below @p n_ids.
      void
      reserve_ids(std::uint64_t n_ids);

      /**
       * Apply one sample taken at @p time [s]: exposure over the interval
       * since the previous sample (trapezoidal; particles absent from
       * @p samples, frozen or not yet emitted, count as not at the
       * surface), then each sampled particle's state and meeting.
       */
      void
      update(double time, const std::vector<Sample> &samples);

      /// The record of the particle with id @p id (a default record when
      /// it has none yet).
      const Record &
      record(std::uint64_t id) const;

      /// Number of ids with a record.
      std::size_t
      n_records() const;

      /// Time of the last sample [s]; NaN before the first.
      double
      last_sample_time() const;

      /// Number of particles whose fronts met.
      std::size_t
      n_meetings() const;

      /// Store the records under @p prefix.
      void
      save_state(StateArchive &archive, const std::string &prefix) const;

      /// Restore what save_state() stored.
      void
      load_state(const StateArchive &archive, const std::string &prefix);

    private:
      std::vector<Record> records;
      double              last_time = std::numeric_limits<double>::quiet_NaN();
      Record              none;
    };
  } // namespace sph
} // namespace sphcast

#endif
