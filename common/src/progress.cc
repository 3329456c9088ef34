#include <cstdio>
#include <iomanip>
#include <sphcast/common/progress.h>
#include <sstream>
#include <sys/resource.h>
#include <unistd.h>

namespace sphcast
{
  Progress::Progress(const double       end_time,
                     const std::string &label,
                     std::ostream      &out,
                     const double       plain_interval)
    : end_time(end_time)
    , label(label)
    , out(out)
    , plain_interval(plain_interval)
    , terminal(::isatty(STDOUT_FILENO) == 1)
    , start(std::chrono::steady_clock::now())
  {}

  double
  Progress::elapsed() const
  {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                         start)
      .count();
  }

  std::string
  Progress::line(const double t, const unsigned long steps) const
  {
    const double wall     = elapsed();
    const double fraction = end_time > 0 ? t / end_time : 1.;
    const double eta = fraction > 0 ? wall * (1. - fraction) / fraction : 0.;
    std::ostringstream s;
    s << label << "  t = " << std::setprecision(4) << std::scientific << t
      << " s  " << std::fixed << std::setprecision(1) << 100. * fraction
      << "%  " << std::setprecision(0)
      << (wall > 0 ? static_cast<double>(steps) / wall : 0.) << " steps/s  ETA "
      << std::setprecision(0) << eta << " s";
    return s.str();
  }

  void
  Progress::update(const double t, const unsigned long steps)
  {
    const double wall = elapsed();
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
