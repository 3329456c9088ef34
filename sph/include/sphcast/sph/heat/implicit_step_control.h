#ifndef sphcast_sph_implicit_step_control_h
#define sphcast_sph_implicit_step_control_h

#include <algorithm>
#include <sphcast/common/state_archive.h>
#include <string>

namespace sphcast
{
  namespace sph
  {
    /**
     * The step of the implicit (backward Euler) heat integration, chosen
     * from an estimate of its local error instead of the explicit scheme's
     * diffusive limit.
     *
     * Backward Euler's local error is `dt^2/2 |H''|`; with the enthalpy
     * rates at the ends of two consecutive steps it is estimated as
     * `e = dt/2 max_i |dH_i/dt(t^{n+1}) - dH_i/dt(t^n)| / c_p,i` [K]: the
     * enthalpy a particle got wrong, in kelvin of its sensible heat (so that
     * the latent heat released on a plateau, where T stands still, is
     * controlled as well). The next step is `dt min(2, max(1/5,
     * 0.9 sqrt(tol/e)))`, no longer than an upper bound the caller gives
     * (a coupling's own step), and the first one the explicit limit.
     */
    class ImplicitStepControl
    {
    public:
      /// Control to a local error of @p tolerance (> 0) times the
      /// temperature scale.
      explicit ImplicitStepControl(double tolerance = 7.5e-4);

      /// Set the temperature scale [K] (the scene's span at the first
      /// implicit step; at least 1 K).
      void
      set_temperature_scale(const double kelvin)
      {
        scale = std::max(1., kelvin);
      }

      /// Whether the temperature scale is set.
      bool
      has_temperature_scale() const
      {
        return scale > 0.;
      }

      /// The local error allowed per step [K]: the relative tolerance times
      /// the scale (times 1 K before it is set).
      double
      tolerance() const
      {
        return tol * (scale > 0. ? scale : 1.);
      }

      /**
       * The next step [s]: @p first [s] (the explicit limit) before any
       * implicit step, else what the last error estimate asks for.
       */
      double
      next_step(double first) const;

      /// Whether an implicit step has planned the next one (next_step()
      /// does not return its argument).
      bool
      has_planned_step() const
      {
        return planned > 0.;
      }

      /**
       * Record an implicit step of @p dt [s] with local error estimate
       * @p error [K]; @p converged false (Newton did not meet its
       * tolerance): the next step is half this one.
       */
      void
      record_step(double dt, double error, bool converged);

      /// The explicit scheme took the last step: the next implicit one
      /// starts again from the first step.
      void
      reset();

      /// Error estimate of the last implicit step [K].
      double
      last_error() const
      {
        return error_estimate;
      }

      /// Implicit steps taken so far.
      unsigned long
      n_steps() const
      {
        return steps;
      }

      /// Add a step's Newton and Krylov iterations to the totals.
      void
      record_iterations(const unsigned int newton, const unsigned int linear)
      {
        newton_iterations += newton;
        linear_iterations += linear;
      }

      /// Newton iterations over all implicit steps.
      unsigned long
      n_newton_iterations() const
      {
        return newton_iterations;
      }

      /// Krylov iterations over all implicit steps.
      unsigned long
      n_linear_iterations() const
      {
        return linear_iterations;
      }

      /// Implicit steps whose Newton iteration did not converge.
      unsigned long
      n_unconverged_steps() const
      {
        return unconverged;
      }

      /// Store the control's state under @p prefix (ends in '/').
      void
      save_state(StateArchive &archive, const std::string &prefix) const;

      /// Restore what save_state() stored; a state without it (saved
      /// before this control existed) restarts the control.
      void
      load_state(const StateArchive &archive, const std::string &prefix);

    private:
      double        tol;
      double        scale             = 0.;
      double        planned           = 0.;
      double        error_estimate    = 0.;
      unsigned long steps             = 0;
      unsigned long unconverged       = 0;
      unsigned long newton_iterations = 0;
      unsigned long linear_iterations = 0;
    };
  } // namespace sph
} // namespace sphcast

#endif
