#include <mutex>
#include <sphcast/common/section_timer.h>

namespace sphcast
{
  namespace
  {
    // Names are shared by all threads (an index cached in a function-local
    // static must mean the same section everywhere); the clock state and
    // the seconds are per thread.
    std::mutex               names_mutex;
    std::vector<std::string> names;

    struct State
    {
      std::vector<double>                   seconds;
      int                                   running = -1;
      std::chrono::steady_clock::time_point last;
    };

    State &
    state()
    {
      thread_local State s;
      return s;
    }
  } // namespace

  unsigned int
  SectionTimer::section(const std::string &name)
  {
    const std::lock_guard<std::mutex> lock(names_mutex);
    // Linear search: a dozen short names, cheaper than hashing.
    for (unsigned int i = 0; i < names.size(); ++i)
      if (names[i] == name)
        return i;
    names.push_back(name);
    return static_cast<unsigned int>(names.size() - 1);
  }

  std::vector<std::pair<std::string, double>>
  SectionTimer::totals()
  {
    // Up to now: the running section gets its time so far.
    boundary(state().running);
    const State                                &s = state();
    const std::lock_guard<std::mutex>           lock(names_mutex);
    std::vector<std::pair<std::string, double>> t;
    for (std::size_t i = 0; i < s.seconds.size(); ++i)
      if (s.seconds[i] > 0.)
        t.emplace_back(names[i], s.seconds[i]);
    return t;
  }

  double
  SectionTimer::total_seconds()
  {
    boundary(state().running);
    double sum = 0.;
    for (const double x : state().seconds)
      sum += x;
    return sum;
  }

  void
  SectionTimer::reset()
  {
    State &s = state();
    s.seconds.assign(s.seconds.size(), 0.);
    s.last = std::chrono::steady_clock::now();
  }

  void
  SectionTimer::boundary(const int next)
  {
    State     &s   = state();
    const auto now = std::chrono::steady_clock::now();
    if (s.running >= 0)
      {
        if (static_cast<std::size_t>(s.running) >= s.seconds.size())
          s.seconds.resize(s.running + 1, 0.);
        s.seconds[s.running] +=
          std::chrono::duration<double>(now - s.last).count();
      }
    s.last    = now;
    s.running = next;
  }

  SectionTimer::Scope::Scope(const unsigned int section)
    : parent(state().running)
  {
    boundary(static_cast<int>(section));
  }

  SectionTimer::Scope::Scope(const std::string &name)
    : Scope(SectionTimer::section(name))
  {}

  SectionTimer::Scope::~Scope()
  {
    boundary(parent);
  }

  void
  SectionTimer::Scope::switch_to(const unsigned int section)
  {
    boundary(static_cast<int>(section));
  }
} // namespace sphcast
