#ifndef sphcast_common_progress_h
#define sphcast_common_progress_h

#include <chrono>
#include <ostream>
#include <string>

namespace sphcast
{
  /**
   * Progress of a time-dependent run: on a terminal one live line
   * (simulated time, percent, steps/s, ETA) rewritten in place; otherwise a
   * plain line every @p plain_interval seconds of wall time, so that logs
   * and CI output stay readable.
   */
  class Progress
  {
  public:
    /// @param end_time simulated end time [s]; @param label shown first.
    Progress(double             end_time,
             const std::string &label,
             std::ostream      &out,
             double             plain_interval = 10.);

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
    std::chrono::steady_clock::time_point start;
    double                                last_report = -1e300;
  };

  /// Peak resident memory of this process so far [bytes].
  unsigned long long
  peak_memory_bytes();
} // namespace sphcast

#endif
