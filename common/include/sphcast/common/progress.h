#ifndef sphcast_common_progress_h
#define sphcast_common_progress_h

#include <chrono>
#include <ostream>
#include <string>

namespace sphcast
{
  /**
   * The wall time a run still needs, estimated from its history. A casting
   * run has two phases of very different steps: the flow phase (an
   * acoustic step of microseconds, until Flow/End time) and then the
   * thermal phase (the melt at rest, at the much larger heat step). One
   * rate over the whole run extrapolates the flow phase's crawl over the
   * thermal phase and overestimates by orders of magnitude; this estimate
   * takes each phase at its own pace:
   *
   * - the rest of the current phase at the rate (simulated per wall
   *   second) measured since that phase began;
   * - the later phase, while it has not begun, as its number of steps
   *   (its length over the step it will use, set_later_step()) times the
   *   wall time per step measured so far. Its steps cost less than the
   *   flow phase's (no continuity and momentum), so this errs on the long
   *   side, and gives way to the measured rate once the phase runs.
   */
  class ProgressEstimator
  {
  public:
    /// @param end_time simulated end time [s].
    explicit ProgressEstimator(double end_time);

    /**
     * The run changes phase at the simulated time @p t [s] (Flow/End
     * time). A time outside (0, end time) means one phase only (the
     * default).
     */
    void
    set_phase_end(double t);

    /// The step the phase after set_phase_end() will use [s]; 0 (the
    /// default) when unknown: the current phase's rate then carries on.
    void
    set_later_step(double dt);

    /**
     * Record the state at wall time @p wall [s] (since any fixed origin,
     * non-decreasing): simulated time @p t [s] after @p steps steps. The
     * first record starts the measurement; so does the first one of the
     * later phase.
     */
    void
    record(double wall, double t, unsigned long steps);

    /// The wall time still needed after the last record [s]; NaN while
    /// no rate has been measured.
    double
    remaining() const;

  private:
    /// One record.
    struct Mark
    {
      double        wall  = 0.;
      double        t     = 0.;
      unsigned long steps = 0;
    };

    /// Whether @p t lies in the later phase.
    bool
    in_later_phase(double t) const;

    double end_time;
    double phase_end  = 0.;
    double later_step = 0.;
    /// Records so far: none, the first of the run, the first of the later
    /// phase.
    bool has_run_start = false, has_later_start = false;
    Mark run_start, later_start, last;
  };

  /**
   * Progress of a time-dependent run: on a terminal one live line
   * (simulated time, percent, steps/s, ETA) rewritten in place; otherwise a
   * plain line every @p plain_interval seconds of wall time, so that logs
   * and CI output stay readable. The ETA is a ProgressEstimator's.
   */
  class Progress
  {
  public:
    /// @param end_time simulated end time [s]; @param label shown first.
    Progress(double             end_time,
             const std::string &label,
             std::ostream      &out,
             double             plain_interval = 10.);

    /// The estimator of the ETA, to tell it the run's phases.
    ProgressEstimator &
    estimator()
    {
      return estimate;
    }

    /// Start the measurement at simulated time @p t [s] after @p steps
    /// steps (the state the run starts from, e.g. after a restart).
    void
    start(double t, unsigned long steps);

    /// Report simulated time @p t [s] after @p steps steps.
    void
    update(double t, unsigned long steps);

    /// Finish the live line.
    void
    finish(double t, unsigned long steps);

    /// Wall time since construction [s].
    double
    elapsed() const;

  private:
    std::string
    line(double t, unsigned long steps) const;

    double                                end_time;
    std::string                           label;
    std::ostream                         &out;
    double                                plain_interval;
    bool                                  terminal;
    std::chrono::steady_clock::time_point start_time;
    double                                last_report = -1e300;
    /// Steps at start(): the steps/s are this run's.
    unsigned long     start_steps = 0;
    ProgressEstimator estimate;
  };

  /// Peak resident memory of this process so far [bytes].
  unsigned long long
  peak_memory_bytes();
} // namespace sphcast

#endif
