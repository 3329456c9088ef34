#ifndef sphcast_common_section_timer_h
#define sphcast_common_section_timer_h

#include <chrono>
#include <string>
#include <utility>
#include <vector>

namespace sphcast
{
  /**
   * Wall time by named section of the time loop, always on: the profile of
   * `sphcast run` (summary.json "profile") and of `sphcast bench`.
   *
   * Time is *exclusive*: a section nested in another (the SPH step inside a
   * coupling step) is charged to itself, and the enclosing section keeps only
   * the rest, so the sections add up to the wall time of the outermost one
   * and shares need no subtraction. Every boundary (entering, switching,
   * leaving a section) is one steady_clock read and a vector add: 180 ns
   * on the project's virtual machine (440 ns with a lookup by name), about
   * 2.5 us per SPH step, below 1e-3 of a step of the casting cases.
   *
   * The state is per thread: call it from the thread that drives the time
   * loop, never from inside an OpenMP region.
   */
  class SectionTimer
  {
  public:
    /// Index of the section named @p name, registered on first use.
    static unsigned int
    section(const std::string &name);

    /// (name, seconds) of every section with time on it, in order of
    /// registration, the running section charged up to now [s].
    static std::vector<std::pair<std::string, double>>
    totals();

    /// Sum of totals() [s].
    static double
    total_seconds();

    /// Zero every section (names stay registered).
    static void
    reset();

    /**
     * A section for the lifetime of this object. switch_to() closes the
     * running section and opens the next with a single clock read, for a
     * sequence of phases.
     */
    class Scope
    {
    public:
      explicit Scope(unsigned int section);
      explicit Scope(const std::string &name);
      ~Scope();
      Scope(const Scope &) = delete;
      Scope &
      operator=(const Scope &) = delete;

      /// End the running phase and start @p section.
      void
      switch_to(unsigned int section);

    private:
      /// Section running when this scope opened (restored on exit); -1 if
      /// none.
      int parent;
    };

  private:
    /// Charge the time since the last boundary to the running section and
    /// make @p next the running one.
    static void
    boundary(int next);
  };
} // namespace sphcast

#endif
