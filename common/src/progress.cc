#include <cmath>
#include <cstdio>
#include <iomanip>
#include <limits>
#include <sphcast/common/progress.h>
#include <sstream>
#include <sys/resource.h>
#include <unistd.h>

namespace sphcast
{
  ProgressEstimator::ProgressEstimator(const double end_time)
    : end_time(end_time)
  {}

  void
  ProgressEstimator::set_phase_end(const double t)
  {
    phase_end = t;
  }

  void
  ProgressEstimator::set_later_step(const double dt)
  {
    later_step = dt;
  }

  bool
  ProgressEstimator::in_later_phase(const double t) const
  {
    return phase_end > 0. && phase_end < end_time && t >= phase_end;
  }

  void
  ProgressEstimator::record(const double        wall,
                            const double        t,
                            const unsigned long steps)
  {
    last = {wall, t, steps};
    if (!has_run_start)
      {
        run_start     = last;
        has_run_start = true;
      }
    if (!has_later_start && in_later_phase(t))
      {
        later_start     = last;
        has_later_start = true;
      }
  }

  double
  ProgressEstimator::remaining() const
  {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (!has_run_start)
      return nan;
    // The measurement of the current phase: from its first record (the
    // later phase's, once it has begun).
    const bool   later = in_later_phase(last.t);
    const Mark  &from  = later && has_later_start ? later_start : run_start;
    const double wall  = last.wall - from.wall;
    const double sim   = last.t - from.t;
    const double rate  = wall > 0. && sim > 0. ? sim / wall : nan;
    if (later || !(phase_end > 0. && phase_end < end_time))
      {
        // The last (or only) phase, at its own pace.
        if (std::isfinite(rate))
          return std::max(0., end_time - last.t) / rate;
        // The later phase has just begun: the step it uses at the cost per
        // step measured before.
        const double run_wall  = last.wall - run_start.wall;
        const double run_steps = static_cast<double>(last.steps) -
                                 static_cast<double>(run_start.steps);
        if (later_step > 0. && run_steps > 0. && run_wall > 0.)
          return (end_time - last.t) / later_step * run_wall / run_steps;
        return nan;
      }
    if (!std::isfinite(rate))
      return nan;
    const double flow = std::max(0., phase_end - last.t) / rate;
    const double n_steps =
      static_cast<double>(last.steps) - static_cast<double>(from.steps);
    if (later_step > 0. && n_steps > 0.)
      return flow + (end_time - phase_end) / later_step * wall / n_steps;
    return flow + (end_time - phase_end) / rate;
  }



  Progress::Progress(const double       end_time,
                     const std::string &label,
                     std::ostream      &out,
                     const double       plain_interval)
    : end_time(end_time)
    , label(label)
    , out(out)
    , plain_interval(plain_interval)
    , terminal(::isatty(STDOUT_FILENO) == 1)
    , start_time(std::chrono::steady_clock::now())
    , estimate(end_time)
  {}

  double
  Progress::elapsed() const
  {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                         start_time)
      .count();
  }

  void
  Progress::start(const double t, const unsigned long steps)
  {
    start_steps = steps;
    estimate.record(elapsed(), t, steps);
  }

  std::string
  Progress::line(const double t, const unsigned long steps) const
  {
    const double       wall     = elapsed();
    const double       fraction = end_time > 0 ? t / end_time : 1.;
    const double       eta      = estimate.remaining();
    std::ostringstream s;
    s << label << "  t = " << std::setprecision(4) << std::scientific << t
      << " s  " << std::fixed << std::setprecision(1) << 100. * fraction
      << "%  " << std::setprecision(0)
      << (wall > 0 ? static_cast<double>(steps - start_steps) / wall : 0.)
      << " steps/s  ETA ";
    if (std::isfinite(eta))
      s << std::setprecision(0) << eta << " s";
    else
      s << "-";
    return s.str();
  }

  void
  Progress::update(const double t, const unsigned long steps)
  {
    const double wall = elapsed();
    estimate.record(wall, t, steps);
    if (terminal)
      {
        if (wall - last_report < 0.2)
          return;
        out << '\r' << line(t, steps) << "\033[K" << std::flush;
      }
    else
      {
        if (wall - last_report < plain_interval)
          return;
        out << line(t, steps) << '\n' << std::flush;
      }
    last_report = wall;
  }

  void
  Progress::finish(const double t, const unsigned long steps)
  {
    estimate.record(elapsed(), t, steps);
    if (terminal)
      out << '\r' << line(t, steps) << "\033[K\n" << std::flush;
    else
      out << line(t, steps) << '\n' << std::flush;
  }

  unsigned long long
  peak_memory_bytes()
  {
    rusage usage{};
    ::getrusage(RUSAGE_SELF, &usage);
    return static_cast<unsigned long long>(usage.ru_maxrss) * 1024ull;
  }
} // namespace sphcast
