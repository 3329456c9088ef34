#ifndef sphcast_apps_run_monitor_h
#define sphcast_apps_run_monitor_h

#include "casting_problem.h"
#include "leak_inspector.h"
#include "particle_output.h"
#include "run_output.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sphcast/common/csv_series.h>
#include <sphcast/common/state_archive.h>
#include <sphcast/sph/simulation.h>
#include <string>
#include <utility>
#include <vector>

namespace sphcast
{
  namespace run_monitor_detail
  {
    /// The fill time is the first time the fill region is this full: a
    /// weakly compressible melt on a disordered lattice never packs the
    /// region's lattice capacity exactly.
    constexpr double fill_threshold = 0.99;

    /// A number, or null in summary.json when it is not finite.
    inline nlohmann::json
    number_or_null(const double v)
    {
      return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
    }
  } // namespace run_monitor_detail

  /// When a run writes its series (the Output section of a run case).
  struct RunOutputSchedule
  {
    /// ParaView fields every this much simulated time [s]; 0: first and
    /// last state only.
    double field_interval = 0.;
    /// The field interval once the melt rests (past Flow/End time) [s];
    /// 0: field_interval throughout.
    double rest_interval = 0.;
    /// Ledger, thermal and probe rows every this much simulated time [s];
    /// 0: at field outputs only.
    double probe_interval = 0.;
  };

  /**
   * What `sphcast run` watches and records while a CastingProblem runs:
   * the series (ledger.csv, thermal.csv, probes.csv, mould_probes.csv, the
   * particle
   * and mould ParaView series) on their schedule, the health check after
   * every step (non-finite state, leaked particles, wall contacts, mass
   * balance), peaks (mould probes, cavity wall), milestones (first solid,
   * fully solid), the fill time, and at the end summary.json and the
   * summary in the log.
   *
   * Its whole state goes into a checkpoint (save_state()), so that a
   * restarted run writes the same rows and summary as one that never
   * stopped.
   */
  template <int dim>
  class RunMonitor
  {
  public:
    /**
     * Watch @p problem (read from @p case_file) and write into @p output.
     * Unless @p restarting, the initial state is written now (fields, the
     * first ledger and thermal rows); a restart restores its series with
     * load_state() instead.
     */
    RunMonitor(const CastingProblem<dim> &problem,
               RunOutput                 &output,
               const RunOutputSchedule   &schedule,
               const std::string         &case_file,
               bool                       restarting);

    /**
     * After each step of the problem (a coupling step with a mould): the
     * health check, the milestones and the series rows that are due.
     * @p sph_steps_before is the SPH step count before the step. Returns
     * false when the run must stop (failure() says why).
     */
    bool
    after_step(unsigned long sph_steps_before);

    /// Why the run stopped; empty while it is healthy.
    const std::string &
    failure() const
    {
      return failure_text;
    }

    /// Add @p note to failure() (where the run may continue).
    void
    add_failure_note(const std::string &note);

    /// Steps of the time loop (coupling steps with a mould) so far, over
    /// restarts.
    unsigned long
    n_loop_steps() const
    {
      return loop_steps;
    }

    /// The next time [s] at which after_step() samples the run (a probe
    /// row or a field output); infinity when it never does.
    double
    next_sample_time() const
    {
      double t = std::numeric_limits<double>::infinity();
      if (schedule.probe_interval > 0.)
        t = std::min(t, next_probe);
      if (schedule.field_interval > 0.)
        t = std::min(t, next_field);
      return t;
    }

    /// Whether every melt particle has solidified (solid fraction 1).
    bool
    fully_solid() const
    {
      return !std::isnan(time_fully_solid);
    }

    /// Wall time of the runs before a restart [s] (0 without one).
    double
    wall_time_before() const
    {
      return wall_before;
    }

    /// The last rows and fields (also of a failed run, but not of a
    /// non-finite state); flush every series.
    void
    finish();

    /**
     * Fill summary.json with the run's figures (wall time @p wall [s] of
     * all runs together), write it, and write the summary to the log.
     */
    void
    write_summary(double wall);

    /**
     * Store the run's own state in @p archive: series rows, output
     * records and schedule, peaks, milestones, counters, and the wall time
     * of all runs so far (@p wall_this_run [s] of this one).
     */
    void
    save_state(StateArchive &archive, double wall_this_run) const;

    /**
     * Restore what save_state() stored. The ParaView files a killed run
     * wrote after its checkpoint are removed; a restart into another
     * directory copies those the collection lists from @p saved_in (the
     * checkpoint's run directory).
     */
    void
    load_state(const StateArchive &archive, const std::string &saved_in);

  private:
    /// The per-particle casting outputs (solidification time, Niyama,
    /// cooling rate) of a run with solidification.
    std::vector<typename ParticleOutput<dim>::Field>
    casting_fields() const;

    /// The particle and mould fields, once per instant.
    void
    write_fields();

    /// A ledger row, once per instant.
    void
    add_ledger_row(const sph::Diagnostics &d);

    /// The thermal, probe and mould probe rows and the mould peaks, once
    /// per instant.
    void
    add_thermal_rows();

    /// Write mould_wall_peaks.csv: per interface point its place, its
    /// peak temperature and when it was reached, and the heat it took.
    void
    write_wall_peak_map() const;

    /// Write fill_sequence.csv: per lattice site of the fill region its
    /// place and when melt first covered it.
    void
    write_fill_sequence() const;

    /// Write front_meetings.csv: per particle enclosed where fronts met,
    /// when, where, and its temperature, solid fraction and time at the
    /// free surface then.
    void
    write_front_meetings() const;

    /// Rewrite mould.pvd from the mould records.
    void
    write_mould_collection() const;

    /// Non-finite state, leaks and wall contacts; sets failure_text.
    void
    check_health(const sph::Diagnostics &d);

    /// Solidification milestones, from the particles (one pass).
    void
    track_solidification();

    /// The fill time and the largest fill fraction.
    void
    track_fill(const sph::Diagnostics &d);

    /// The summary.json entries of the energy ledgers.
    void
    summarise_energy(nlohmann::json &s) const;

    /// The summary.json entries of solidification, fill and wall contacts.
    void
    summarise_casting(nlohmann::json &s) const;

    /// The summary.json entries of the mould's peaks.
    void
    summarise_mould(nlohmann::json &s) const;

    /// The summary of the run in the log.
    void
    log_summary(const nlohmann::json &s, double wall);

    /// Add the wall time since the last call to the phase of the step that
    /// just ended (the melt flowing or at rest at its start).
    void
    track_phase_wall();

    const CastingProblem<dim>  &problem;
    const sph::Simulation<dim> &sim;
    RunOutput                  &out;
    const RunOutputSchedule     schedule;
    const bool                  with_solidification;
    const bool                  with_fill;

    ParticleOutput<dim>                         particle_output;
    std::vector<std::pair<double, std::string>> mould_records;
    CsvSeries                                  *ledger      = nullptr;
    CsvSeries                                  *thermal_csv = nullptr;
    CsvSeries                                  *probe_csv   = nullptr;
    /// probes.csv: the scene's point probes, wall sensors, level gauges.
    CsvSeries         *instrument_csv = nullptr;
    LeakInspector<dim> leaks;

    /// Output schedule: the instants last written, the next ones due.
    double last_field_time = -1., last_ledger_time = -1.,
           last_thermal_time = -1.;
    double next_field = 0., next_probe = 0.;

    sph::Diagnostics initial;
    /// Milestones [s] (NaN: not reached) and peaks.
    double time_fully_solid, time_first_solid, max_solid = 0.;
    /// Peaks per mould probe and over the cavity wall [°C], and when the
    /// wall's was reached [s].
    std::vector<double> peak_probe;
    double              peak_wall, peak_wall_time;
    /// Per interface point (the cavity wall) its peak [°C] and when it was
    /// reached [s] (NaN: never above its start).
    std::vector<double> wall_peak, wall_peak_time;
    /// The coupling's largest step error of the energy ledger so far.
    double last_step_error = 0.;
    double fill_time, fill_max = 0.;

    std::string        failure_text;
    bool               non_finite            = false;
    std::size_t        n_wall_contact_checks = 0, max_wall_contacts = 0;
    double             deepest_wall_contact = 0.;
    double             max_mass_error       = 0.;
    unsigned long long particle_steps       = 0;
    unsigned long      loop_steps           = 0;
    double             wall_before          = 0.;
    /**
     * Wall time of the time loop over all runs [s]: in steps that began
     * with the melt flowing (filling, settling) and at rest (the thermal
     * phase), and the loop's wall time when the fill time and the fully
     * solid milestone were reached (NaN: not yet). Wall-clock figures, not
     * state: a restart continues them, a bitwise comparison leaves them
     * out.
     */
    double wall_flow = 0., wall_rest = 0.;
    double wall_at_fill, wall_at_fully_solid;
    /// The clock at the end of the last step, and the simulated time then.
    std::chrono::steady_clock::time_point last_tick;
    double                                last_tick_time = 0.;
  };
} // namespace sphcast

#endif
