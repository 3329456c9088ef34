/**
 * @file
 * The implicit (backward Euler) step of ThermalSolver: Newton on the
 * enthalpies with the linear systems solved by SUNDIALS' GMRES, and the
 * error estimate that chooses the next step.
 */
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <nvector/nvector_serial.h>
#include <sphcast/sph/heat/thermal_solver.h>
#include <stdexcept>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_spgmr.h>

namespace sphcast
{
  namespace sph
  {
    namespace
    {
      /**
       * The Newton system per unit mass, `J = I + (dt/m_i) A D`: A the
       * conduction's conductance graph (plus the external terms' diagonal),
       * D = dT/dH per particle. Rows of particles that do not evolve are
       * the identity.
       */
      struct NewtonJacobian
      {
        const ConductanceGraph    *graph;
        const std::vector<double> *external_diagonal;
        std::vector<double>        dT_dH;
        std::vector<double>        row_scale; // dt/m_i, 0 where inactive
        std::vector<double>        preconditioner;

        void
        apply(const double *v, double *z) const
        {
          const std::size_t n = row_scale.size();
          for (std::size_t i = 0; i < n; ++i)
            {
              if (row_scale[i] == 0.)
                {
                  z[i] = v[i];
                  continue;
                }
              double a = ((*graph).diagonal[i] + (*external_diagonal)[i]) *
                         dT_dH[i] * v[i];
              for (std::size_t k = graph->row_start[i];
                   k < graph->row_start[i + 1];
                   ++k)
                {
                  const std::size_t j = graph->column[k];
                  a += graph->value[k] * dT_dH[j] * v[j];
                }
              z[i] = v[i] + row_scale[i] * a;
            }
        }
      };

      int
      jacobian_times(void *data, N_Vector v, N_Vector z)
      {
        static_cast<const NewtonJacobian *>(data)->apply(N_VGetArrayPointer(v),
                                                         N_VGetArrayPointer(z));
        return 0;
      }

      int
      jacobi_solve(void    *data,
                   N_Vector r,
                   N_Vector z,
                   realtype /*tolerance*/,
                   int /*left_or_right*/)
      {
        const auto   &J  = *static_cast<const NewtonJacobian *>(data);
        const double *rr = N_VGetArrayPointer(r);
        double       *zz = N_VGetArrayPointer(z);
        for (std::size_t i = 0; i < J.preconditioner.size(); ++i)
          zz[i] = rr[i] / J.preconditioner[i];
        return 0;
      }

      /// SUNDIALS objects of one solve, freed in reverse order.
      class Gmres
      {
      public:
        Gmres(std::vector<double> &x,
              std::vector<double> &b,
              std::vector<double> &scale,
              NewtonJacobian      &J)
        {
          if (SUNContext_Create(nullptr, &context) != 0)
            throw std::runtime_error("SUNDIALS: no context");
          const auto n = static_cast<sunindextype>(x.size());
          vx           = N_VMake_Serial(n, x.data(), context);
          vb           = N_VMake_Serial(n, b.data(), context);
          vs           = N_VMake_Serial(n, scale.data(), context);
          solver       = SUNLinSol_SPGMR(vx, SUN_PREC_LEFT, 40, context);
          if (!vx || !vb || !vs || !solver)
            throw std::runtime_error("SUNDIALS: GMRES set-up failed");
          SUNLinSol_SPGMRSetMaxRestarts(solver, 5);
          SUNLinSolSetATimes(solver, &J, jacobian_times);
          SUNLinSolSetPreconditioner(solver, &J, nullptr, jacobi_solve);
          SUNLinSolSetScalingVectors(solver, vs, vs);
          if (SUNLinSolInitialize(solver) != 0 ||
              SUNLinSolSetup(solver, nullptr) != 0)
            throw std::runtime_error("SUNDIALS: GMRES initialisation failed");
        }

        ~Gmres()
        {
          SUNLinSolFree(solver);
          N_VDestroy(vs);
          N_VDestroy(vb);
          N_VDestroy(vx);
          SUNContext_Free(&context);
        }

        Gmres(const Gmres &) = delete;
        Gmres &
        operator=(const Gmres &) = delete;

        /// Solve J x = b to @p tolerance (scaled 2-norm of the
        /// preconditioned residual); returns the iterations.
        unsigned int
        solve(const double tolerance)
        {
          SUNLinSolSetZeroGuess(solver, SUNTRUE);
          N_VConst(0., vx);
          const int flag = SUNLinSolSolve(solver, nullptr, vx, vb, tolerance);
          // A positive flag (tolerance not met, residual reduced) still
          // gives a Newton direction; the next iteration's residual shows
          // whether it helped.
          if (flag < 0)
            throw std::runtime_error(
              "ThermalSolver: the implicit step's GMRES failed (SUNDIALS "
              "flag " +
              std::to_string(flag) + ")");
          return static_cast<unsigned int>(SUNLinSolNumIters(solver));
        }

      private:
        SUNContext      context = nullptr;
        N_Vector        vx = nullptr, vb = nullptr, vs = nullptr;
        SUNLinearSolver solver = nullptr;
      };
    } // namespace



    template <int dim>
    typename ThermalSolver<dim>::ImplicitSolveReport
    ThermalSolver<dim>::solve_implicit(Particles<dim>      &particles,
                                       const CellList<dim> &cells,
                                       const double         dt,
                                       const ImplicitTerms &extra)
    {
      const std::size_t n   = particles.n_particles();
      const bool        sol = particles.solidification_enabled;
      start_temperature     = particles.temperature;
      if (sol)
        start_solid_fraction = particles.solid_fraction;
      const std::vector<double> H0 = particles.enthalpy;

      // The tolerance's scale: the scene's temperature span at its first
      // implicit step (melt against mould, wall or chill).
      if (!step_control.has_temperature_scale())
        {
          double lo = std::numeric_limits<double>::infinity(), hi = -lo;
          for (std::size_t i = 0; i < n; ++i)
            if (role(particles, i) != ThermalRole::adiabatic)
              {
                lo = std::min(lo, particles.temperature[i]);
                hi = std::max(hi, particles.temperature[i]);
              }
          step_control.set_temperature_scale(hi > lo ? hi - lo : 1.);
        }
      // The Newton tolerance: a fiftieth of the step's error tolerance,
      // so that the step's error is the time discretisation's.
      const double       newton_tolerance = 0.02 * step_control.tolerance();
      const unsigned int max_newton       = 25;

      std::vector<double> H = H0, H_base = H0, H_best = H0, delta(n, 0.),
                          residual(n, 0.), inverse_cp(n, 0.),
                          external_diagonal(n, 0.), rhs(n, 0.), x(n, 0.);
      // GMRES wraps rhs, x, inverse_cp and J's arrays, which keep their
      // storage from here on: one set-up per step, not per iteration.
      std::unique_ptr<Gmres> gmres;
      NewtonJacobian         J;
      J.graph             = &graph;
      J.external_diagonal = &external_diagonal;
      J.dT_dH.assign(n, 0.);
      J.row_scale.assign(n, 0.);
      J.preconditioner.assign(n, 1.);

      // The per-particle passes below (T(H), the residual, dT/dH, the kink
      // clamp) write only their own particle's entries and reduce by a
      // maximum at most: in parallel, with results that do not depend on
      // the threads. The inverse T(H) of each is most of a Newton
      // iteration's serial work.
      const std::ptrdiff_t n_loop    = n;
      const int            team      = team_size(n);
      const auto           set_state = [&](const std::vector<double> &HH) {
#pragma omp parallel for num_threads(team) if (team > 1) schedule(static)
        for (std::ptrdiff_t i = 0; i < n_loop; ++i)
          if (role(particles, i) == ThermalRole::active)
            {
              const ThermalState s     = model(particles, i).state(HH[i]);
              particles.temperature[i] = s.temperature;
              if (sol)
                particles.solid_fraction[i] = s.solid_fraction;
            }
      };

      ImplicitSolveReport report;
      double              norm_base = std::numeric_limits<double>::infinity();
      double              norm_best = norm_base;
      double              lambda    = 1.;
      unsigned int        halvings  = 0;
      for (unsigned int evaluations = 0; evaluations < 4 * max_newton;
           ++evaluations)
        {
          // The residual at the iterate H, per unit mass [J/kg], and its
          // largest value in kelvin of sensible heat.
          set_state(H);
          compute_rates(particles, cells);
          std::fill(external_diagonal.begin(), external_diagonal.end(), 0.);
          if (extra)
            extra(particles, external_diagonal);
          double norm = 0.;
#pragma omp parallel for num_threads(team) if (team > 1) schedule(static) \
  reduction(max                                                           \
            : norm)
          for (std::ptrdiff_t i = 0; i < n_loop; ++i)
            {
              if (roles[i] != ThermalRole::active)
                {
                  // Identity rows; GMRES needs a positive scale everywhere.
                  residual[i]   = 0.;
                  inverse_cp[i] = 1.;
                  continue;
                }
              inverse_cp[i] =
                1. /
                model(particles, i).specific_heat(particles.temperature[i]);
              residual[i] = H[i] - H0[i] - dt * particles.enthalpy_rate[i];
              norm = std::max(norm, std::abs(residual[i]) * inverse_cp[i]);
            }
          if (!std::isfinite(norm))
            throw std::runtime_error(
              "ThermalSolver: the implicit step's Newton iteration "
              "diverged (a temperature is not finite)");
          if (norm < norm_best)
            {
              norm_best = norm;
              H_best    = H;
            }
          // A Newton step that raised the residual is halved.
          if (norm > norm_base && halvings < 4)
            {
              lambda *= 0.5;
              ++halvings;
              for (std::size_t i = 0; i < n; ++i)
                H[i] = H_base[i] + lambda * delta[i];
              continue;
            }
          if (norm <= newton_tolerance)
            {
              report.converged = true;
              break;
            }
          if (report.newton_iterations == max_newton)
            break;

          // The Jacobian: the conductances and dT/dH at the iterate, by a
          // one-sided difference over a millikelvin of sensible heat, on
          // the side Newton will move to (against the residual). At a kink
          // (the Scheil plateau's solid end, where the kink clamp below
          // leaves cooling particles) a central difference averaged the
          // plateau's 0 with the solid's 1/c_p, and Newton converged at a
          // rate of one half.
          // The conductances at the iterate's k: held at the start's, a
          // freezing particle (k from 90 to 167 W/mK in A356) made Newton
          // converge linearly, at a rate near 0.85.
          conduction.conductance_graph(
            particles, cells, roles, conductivity, wall_htc, graph);
#pragma omp parallel for num_threads(team) if (team > 1) schedule(static)
          for (std::ptrdiff_t i = 0; i < n_loop; ++i)
            {
              if (roles[i] != ThermalRole::active)
                {
                  J.row_scale[i]      = 0.;
                  J.preconditioner[i] = 1.;
                  rhs[i]              = 0.;
                  continue;
                }
              const EnthalpyModel &m  = model(particles, i);
              const double         dH = 1e-3 / inverse_cp[i];
              const double         T  = particles.temperature[i];
              J.dT_dH[i]              = residual[i] > 0. ?
                                          (T - m.state(H[i] - dH).temperature) / dH :
                                          (m.state(H[i] + dH).temperature - T) / dH;
              J.row_scale[i]          = dt / particles.mass[i];
              J.preconditioner[i] =
                1. + J.row_scale[i] *
                       (graph.diagonal[i] + external_diagonal[i]) * J.dT_dH[i];
              rhs[i] = -residual[i];
            }
          // GMRES in place: b = -R in delta, the solution overwrites x.
          if (!gmres)
            gmres = std::make_unique<Gmres>(x, rhs, inverse_cp, J);
          // SPGMR's test is on the scaled, preconditioned residual: a
          // tolerance relative to b itself, where the diagonal is large
          // (long steps), let it stop almost at once, and Newton then
          // converged linearly at a rate near 0.75.
          double b2 = 0.;
          for (std::size_t i = 0; i < n; ++i)
            b2 += std::pow(rhs[i] * inverse_cp[i] / J.preconditioner[i], 2);
          report.linear_iterations += gmres->solve(
            std::max(1e-4 * std::sqrt(b2), 1e-3 * newton_tolerance));
          std::copy(x.begin(), x.end(), delta.begin());
          // A particle whose update crosses a kink of T(H) (the liquidus,
          // the plateau's ends) stops at it: beyond it the slope Newton
          // used is wrong, and particles that jumped back and forth across
          // the Scheil plateau's end kept Newton from converging (a sixth
          // of the steps of the main case at a tolerance of 2 K).
#pragma omp parallel for num_threads(team) if (team > 1) schedule(static)
          for (std::ptrdiff_t i = 0; i < n_loop; ++i)
            if (roles[i] == ThermalRole::active && delta[i] != 0.)
              {
                const EnthalpyModel &m = model(particles, i);
                if (!m.solidifies())
                  continue;
                const double from = H[i], to = H[i] + delta[i];
                for (const double kink : m.kinks())
                  if ((from - kink) * (to - kink) < 0. &&
                      std::abs(from - kink) > 1e-9 * std::abs(kink))
                    delta[i] = kink - from;
              }
          H_base    = H;
          norm_base = norm;
          lambda    = 1.;
          halvings  = 0;
          for (std::size_t i = 0; i < n; ++i)
            H[i] = H_base[i] + delta[i];
          ++report.newton_iterations;
        }
      // The state of the best iterate (the converged one, if any); the
      // enthalpies stay at H^n for integrate().
      set_state(H_best);
      particles.enthalpy = H0;
      report.residual    = norm_best;
      implicit_report    = report;
      implicit_pending   = true;
      return report;
    }



    template <int dim>
    void
    ThermalSolver<dim>::record_step_error(const Particles<dim> &particles,
                                          const double          dt)
    {
      const std::size_t n = particles.n_particles();
      if (implicit_pending)
        {
          // dt/2 |dH/dt(t^{n+1}) - dH/dt(t^n)| / c_p: backward Euler's
          // local error dt^2/2 |H''|, in kelvin of sensible heat.
          double error = 0.;
          if (previous_rate.size() == n)
            for (std::size_t i = 0; i < n; ++i)
              if (roles[i] == ThermalRole::active)
                {
                  const double e =
                    0.5 * dt *
                    std::abs(particles.enthalpy_rate[i] - previous_rate[i]) /
                    model(particles, i).specific_heat(particles.temperature[i]);
                  error = std::max(error, e);
                }
          step_control.record_step(dt, error, implicit_report.converged);
          step_control.record_iterations(implicit_report.newton_iterations,
                                         implicit_report.linear_iterations);
          implicit_pending = false;
        }
      else
        step_control.reset();
      previous_rate = particles.enthalpy_rate;
    }



    template ThermalSolver<2>::ImplicitSolveReport
    ThermalSolver<2>::solve_implicit(Particles<2> &,
                                     const CellList<2> &,
                                     double,
                                     const ImplicitTerms &);
    template ThermalSolver<3>::ImplicitSolveReport
    ThermalSolver<3>::solve_implicit(Particles<3> &,
                                     const CellList<3> &,
                                     double,
                                     const ImplicitTerms &);
    template void
    ThermalSolver<2>::record_step_error(const Particles<2> &, double);
    template void
    ThermalSolver<3>::record_step_error(const Particles<3> &, double);
  } // namespace sph
} // namespace sphcast
