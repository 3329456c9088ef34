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
  ProgressEstimator::set_later_step(const double dt, const double outer_dt)
  {
    later_step     = dt;
    later_outer_dt = outer_dt;
  }

  bool
  ProgressEstimator::in_later_phase(const double t) const
  {
    return phase_end > 0. && phase_end < end_time && t >= phase_end;
  }

  void
  ProgressEstimator::record(const double        wall,
                            const double        t,
                            const unsigned long steps,
                            const unsigned long outer_steps,
                            const double        outer_wall)
  {
    last = {wall, t, steps, outer_steps, outer_wall};
    const bool phase_begins =
      !has_start || (!has_later_start && in_later_phase(t));
    has_later_start = has_later_start || in_later_phase(t);
    has_start       = true;
    if (phase_begins)
      {
        phase_start = window = previous_window = last;
        return;
      }
    // A new window once the current one spans a tenth of the phase: the
    // measurement covers the last tenth to fifth.
    if (last.wall - window.wall >= 0.1 * (last.wall - phase_start.wall))
      {
        previous_window = window;
        window          = last;
      }
  }

  double
  ProgressEstimator::later_phase_cost(const Mark &from) const
  {
    const double nan    = std::numeric_limits<double>::quiet_NaN();
    const double length = end_time - std::max(phase_end, last.t);
    const double wall   = last.wall - from.wall;
    const double outer  = last.outer_wall - from.outer_wall;
    const double n_steps =
      static_cast<double>(last.steps) - static_cast<double>(from.steps);
    const double n_outer = static_cast<double>(last.outer_steps) -
                           static_cast<double>(from.outer_steps);
    if (!(later_step > 0.) || !(n_steps > 0.) || !(wall > 0.))
      return nan;
    // Without outer steps in the later phase (or none measured yet) their
    // work stays in the cost per step.
    if (!(later_outer_dt > 0.) || !(n_outer > 0.))
      return length / later_step * wall / n_steps;
    return length / later_step * (wall - outer) / n_steps +
           length / later_outer_dt * outer / n_outer;
  }

  double
  ProgressEstimator::remaining() const
  {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (!has_start)
      return nan;
    const Mark  &from = previous_window;
    const double wall = last.wall - from.wall;
    const double sim  = last.t - from.t;
    const double rate = wall > 0. && sim > 0. ? sim / wall : nan;
    if (in_later_phase(last.t) || !(phase_end > 0. && phase_end < end_time))
      {
        // The last (or only) phase, at its own pace; at its very start
        // (no rate yet), from its steps.
        if (std::isfinite(rate))
          return std::max(0., end_time - last.t) / rate;
        return later_phase_cost(from);
      }
    if (!std::isfinite(rate))
      return nan;
    const double flow  = std::max(0., phase_end - last.t) / rate;
    const double later = later_phase_cost(from);
    return flow +
           (std::isfinite(later) ? later : (end_time - phase_end) / rate);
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
  Progress::start(const double        t,
                  const unsigned long steps,
                  const unsigned long outer_steps,
                  const double        outer_wall)
  {
    start_steps = steps;
    estimate.record(elapsed(), t, steps, outer_steps, outer_wall);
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
  Progress::update(const double        t,
                   const unsigned long steps,
                   const unsigned long outer_steps,
                   const double        outer_wall)
  {
    const double wall = elapsed();
    estimate.record(wall, t, steps, outer_steps, outer_wall);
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
