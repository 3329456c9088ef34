#include <algorithm>
#include <cmath>
#include <sphcast/sph/heat/implicit_step_control.h>
#include <stdexcept>

namespace sphcast
{
  namespace sph
  {
    ImplicitStepControl::ImplicitStepControl(const double tolerance)
      : tol(tolerance)
    {
      if (!(tolerance > 0.))
        throw std::invalid_argument(
          "implicit step control: the tolerance must be positive");
    }



    double
    ImplicitStepControl::next_step(const double first) const
    {
      return planned > 0. ? planned : first;
    }



    void
    ImplicitStepControl::record_step(const double dt,
                                     const double error,
                                     const bool   converged)
    {
      error_estimate = error;
      ++steps;
      if (!converged)
        {
          ++unconverged;
          planned = 0.5 * dt;
          return;
        }
      // First order: the local error is second order in the step, so the
      // step scales with the square root of the error's share of the
      // tolerance; a safety factor, at most doubled, at least a fifth.
      const double factor =
        error > 0. ?
          std::min(2., std::max(0.2, 0.9 * std::sqrt(tolerance() / error))) :
          2.;
      planned = dt * factor;
    }



    void
    ImplicitStepControl::reset()
    {
      planned = 0.;
    }



    void
    ImplicitStepControl::save_state(StateArchive      &archive,
                                    const std::string &prefix) const
    {
      archive.put_reals(prefix + "reals", {planned, error_estimate, scale});
      archive.put_integers(prefix + "counts",
                           {static_cast<std::int64_t>(steps),
                            static_cast<std::int64_t>(unconverged),
                            static_cast<std::int64_t>(newton_iterations),
                            static_cast<std::int64_t>(linear_iterations)});
    }



    void
    ImplicitStepControl::load_state(const StateArchive &archive,
                                    const std::string  &prefix)
    {
      if (!archive.contains(prefix + "reals"))
        {
          *this = ImplicitStepControl(tol);
          return;
        }
      const auto &r  = archive.reals(prefix + "reals");
      const auto &c  = archive.integers(prefix + "counts");
      planned        = r.at(0);
      error_estimate = r.at(1);
      // A state saved before the scale was kept sets it again.
      scale             = r.size() > 2 ? r[2] : 0.;
      steps             = static_cast<unsigned long>(c.at(0));
      unconverged       = static_cast<unsigned long>(c.at(1));
      newton_iterations = static_cast<unsigned long>(c.at(2));
      linear_iterations = static_cast<unsigned long>(c.at(3));
    }
  } // namespace sph
} // namespace sphcast
