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
   * - the rest of the current phase at its recent rate (simulated per wall
   *   second, over the last tenth to fifth of the phase so far, so that a
   *   filling cavity's growing cost per step is followed);
   * - the later phase, while it has not begun, from the steps it will
   *   take: its length over its step (set_later_step()) times the recent
   *   wall time per step, plus, where steps are grouped into outer steps
   *   with work of their own (a coupling step's mould solve), its length
   *   over the outer step times the recent wall time per outer step. A
   *   thermal step costs less than a flow step (no continuity and
   *   momentum), so this errs on the long side; once the phase runs, its
   *   own measured rate takes over.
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

    /**
     * The steps of the phase after set_phase_end(): @p dt [s] each, grouped
     * into outer steps of @p outer_dt [s] (0: no outer steps). @p dt = 0
     * (the default) when unknown: the current phase's rate then carries
     * on.
     */
    void
    set_later_step(double dt, double outer_dt = 0.);

    /**
     * Record the state at wall time @p wall [s] (since any fixed origin,
     * non-decreasing): simulated time @p t [s] after @p steps steps, of
     * which @p outer_steps outer steps took @p outer_wall [s] of wall time
     * in work of their own. The first record starts the measurement; so
     * does the first one of the later phase.
     */
    void
    record(double        wall,
           double        t,
           unsigned long steps,
           unsigned long outer_steps = 0,
           double        outer_wall  = 0.);

    /// The wall time still needed after the last record [s]; NaN while
    /// no rate has been measured.
    double
    remaining() const;

  private:
    /// One record.
    struct Mark
    {
      double        wall        = 0.;
      double        t           = 0.;
      unsigned long steps       = 0;
      unsigned long outer_steps = 0;
      double        outer_wall  = 0.;
    };

    /// Whether @p t lies in the later phase.
    bool
    in_later_phase(double t) const;

    /// The later phase's cost [s] from the costs measured since @p from.
    double
    later_phase_cost(const Mark &from) const;

    double end_time;
    double phase_end      = 0.;
    double later_step     = 0.;
    double later_outer_dt = 0.;
    /// Whether the run's first record, and the later phase's, were seen.
    bool has_start = false, has_later_start = false;
    /// The current phase's first record; the start of the recent window
    /// and of the one before it (the measurement spans both); the last.
    Mark phase_start, window, previous_window, last;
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
    /// steps (the state the run starts from, e.g. after a restart); the
    /// outer steps as in update().
    void
    start(double        t,
          unsigned long steps,
          unsigned long outer_steps = 0,
          double        outer_wall  = 0.);

    /// Report simulated time @p t [s] after @p steps steps, of which
    /// @p outer_steps outer steps took @p outer_wall [s] in work of their
    /// own (ProgressEstimator::record()).
    void
    update(double        t,
           unsigned long steps,
           unsigned long outer_steps = 0,
           double        outer_wall  = 0.);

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
