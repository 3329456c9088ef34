// MouldSolver time stepping: the theta scheme on the specific energy with
// its Newton/Picard loop, and SUNDIALS ARKODE with the operations it calls
// back (right-hand side, mass, Jacobian, preconditioner, linear solves).
#include "mould_solver_impl.h"

#include <arkode/arkode_arkstep.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <stdexcept>

namespace sphcast
{
  namespace fem
  {
    using namespace dealii;
    using internal::MatrixType;
    using internal::VectorType;



    template <int dim>
    void
    MouldSolver<dim>::Impl::advance_theta(const double dt)
    {
      old_ghosted = ghosted;
      // first iterate: the old field with the new prescribed temperatures
      solution = ghosted;
      apply_dirichlet(solution, t + dt);
      ghosted = solution;

      const bool   linear = linear_materials && !has_radiation;
      VectorType   rhs(owned, comm), delta(owned, comm);
      unsigned int it = 0;
      for (;;)
        {
          ++it;
          const bool reuse = linear && matrix_valid && matrix_dt == dt &&
                             matrix_heated == heat_pending &&
                             !boundaries_time_dependent();
          assemble_theta(ghosted,
                         old_ghosted,
                         dt,
                         homogeneous,
                         rhs,
                         reuse ? nullptr : &matrix);
          // Later Newton/Picard iterations keep the step's first AMG
          // hierarchy: the matrix changes little within a step, and CG
          // measures the true residual, so only the iteration count can
          // suffer.
          last_cg       = solve(matrix, delta, rhs, !reuse && it == 1);
          matrix_valid  = true;
          matrix_dt     = dt;
          matrix_heated = heat_pending;
          homogeneous.distribute(delta);
          solution += delta;
          ghosted = solution;
          if (linear)
            break;
          const double change = delta.linfty_norm();
          if (change < settings.nonlinear_tolerance)
            break;
          if (it >= settings.max_nonlinear_iterations)
            throw std::runtime_error(
              "sphcast mould solver: Newton/Picard did not converge in " +
              std::to_string(it) + " iterations at t = " +
              std::to_string(t + dt) + " s (last update " +
              std::to_string(change) + " K); reduce the time step");
        }
      last_nonlinear = it;

      // The converged residual with hanging nodes only: its Dirichlet rows
      // are the heat that the prescribed temperatures supplied.
      const auto heat =
        assemble_theta(ghosted, old_ghosted, dt, hanging, rhs, nullptr);
      double reaction = 0.;
      for (const auto &d : dirichlet_dofs)
        reaction -= rhs[d.first];
      reaction = Utilities::MPI::sum(reaction, comm);
      inflow += heat.first + reaction;
      source_total += heat.second;
      step_energy = stored_energy_change(ghosted, old_ghosted);
    }



    template <int dim>
    std::vector<double>
    MouldSolver<dim>::Impl::response_at_samples(
      const std::vector<double> &heat_joules,
      const double               relative_tolerance)
    {
      // The last theta step's matrix is the Jacobian of its residual in
      // joules: solved for a load of joules it gives kelvin. ARKODE keeps
      // no such matrix, and a restart or a refinement drops it.
      if (settings.time_scheme == TimeScheme::arkode || !matrix_valid || !amg)
        return {};
      VectorType                           rhs(owned, comm);
      FEFaceValues<dim>                    fe_face(mapping,
                                fe,
                                face_quadrature,
                                update_values | update_JxW_values);
      Vector<double>                       cell_rhs(fe.n_dofs_per_cell());
      std::vector<types::global_dof_index> dofs(fe.n_dofs_per_cell());
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            bool on_cavity = false;
            cell_rhs       = 0.;
            for (const unsigned int f : cell->face_indices())
              if (cell->face(f)->at_boundary() &&
                  is_cavity[cell->face(f)->boundary_id()])
                {
                  add_pending_heat(
                    cell, f, fe_face, 1., cell_rhs, &heat_joules);
                  on_cavity = true;
                }
            if (!on_cavity)
              continue;
            cell->get_dof_indices(dofs);
            homogeneous.distribute_local_to_global(cell_rhs, dofs, rhs);
          }
      rhs.compress(VectorOperation::add);
      VectorType response(owned, comm);
      solve(matrix, response, rhs, false, relative_tolerance);
      homogeneous.distribute(response);
      VectorType field(owned, relevant, comm);
      field = response;
      return evaluate(samples, false, &field);
    }



    template <int dim>
    void
    MouldSolver<dim>::Impl::advance_arkode(const double dt)
    {
      // ARKODE integrates a fixed ODE; a new one starts whenever what it
      // integrates changes: c_p (mass matrix frozen at the start of the
      // call), the call length (coupled heat is a rate over it) or the
      // coupled heat itself.
      const bool restart = !arkode || !arkode_started || !linear_materials ||
                           dt != arkode_dt || heat_pending || heat_was_pending;
      arkode_dt = dt;
      // The heat that came in is the time integral of the boundary heat-flow
      // rate, which ARKODE does not integrate for us: Simpson's rule on
      // the mid-point and the ends of the call. (deal.II's wrapper makes
      // ARKODE stop at each point, which costs steps: more points would make
      // the estimate better and the integration slower.)
      // With prescribed temperatures the heat comes from the balance below,
      // so the mid-point is not needed.
      const unsigned int n_sub = has_dirichlet ? 1 : 2;
      old_ghosted              = ghosted;
      double heat = assemble_ode(&ghosted, t, nullptr, nullptr, nullptr);
      if (restart)
        build_arkode();
      long int steps_before = 0;
      if (!restart) // a new ARKODE has no memory before its first solve
        ARKStepGetNumSteps(arkode->get_arkode_memory(), &steps_before);
      VectorType y(owned, comm);
      y = solution;
      for (unsigned int k = 1; k <= n_sub; ++k)
        {
          const double t_k = k == n_sub ? t + dt : t + dt * k / n_sub;
          arkode_error.clear();
          arkode->solve_ode_incrementally(y, t_k);
          if (!arkode_error.empty())
            {
              arkode.reset();
              arkode_started = false;
              throw std::runtime_error(
                "sphcast mould solver: ARKODE failed in the step to t = " +
                std::to_string(t_k) + " s: " + arkode_error);
            }
          solution = y;
          apply_dirichlet(solution, t_k);
          ghosted = solution;
          heat += (k == n_sub ? 1. : (k % 2 == 1 ? 4. : 2.)) *
                  assemble_ode(&ghosted, t_k, nullptr, nullptr, nullptr);
        }
      heat *= dt / (3. * n_sub);
      arkode_started       = true;
      heat_was_pending     = heat_pending;
      long int steps_after = 0;
      ARKStepGetNumSteps(arkode->get_arkode_memory(), &steps_after);
      last_nonlinear = steps_after - steps_before;
      step_energy    = stored_energy_change(ghosted, old_ghosted);
      if (has_dirichlet)
        {
          // Prescribed temperatures: the ARKODE state carries no reaction,
          // so their heat is what the balance needs (stated in the docs).
          heat = step_energy;
        }
      inflow += heat;
    }



    template <int dim>
    void
    MouldSolver<dim>::Impl::build_arkode()
    {
      const bool linear = linear_materials && !has_radiation;
      typename SUNDIALS::ARKode<VectorType>::AdditionalData data(
        t,
        1e300,
        arkode_dt,
        arkode_dt,
        1e-12,
        settings.arkode_maximum_order,
        10,
        linear,
        linear && !boundaries_time_dependent() && !source,
        true,
        3,
        settings.arkode_absolute_tolerance,
        settings.arkode_relative_tolerance);
      arkode = std::make_unique<SUNDIALS::ARKode<VectorType>>(data, comm);

      // The state's constrained entries are placeholders: every evaluation
      // imposes the prescribed temperatures and hanging-node values first
      // (arkode_ghosted_state()).
      arkode->implicit_function =
        [this](const double time, const VectorType &y, VectorType &f) {
          const VectorType g = arkode_ghosted_state(time, y);
          assemble_ode(&g, time, &f, nullptr, nullptr);
          return 0;
        };
      arkode->custom_setup = [this](void *arkode_mem) {
        ARKStepSetErrHandlerFn(
          arkode_mem,
          [](int code,
             const char *,
             const char *function,
             char       *msg,
             void       *data) {
            if (code < 0)
              *static_cast<std::string *>(data) =
                std::string(function) + ": " + msg;
          },
          &arkode_error);
      };
      set_arkode_mass_operations(settings.mass_matrix == MassMatrix::lumped);
      set_arkode_jacobian_operations();
    }



    template <int dim>
    VectorType
    MouldSolver<dim>::Impl::arkode_ghosted_state(const double      time,
                                                 const VectorType &y) const
    {
      VectorType full(y);
      apply_dirichlet(full, time);
      VectorType g(owned, relevant, comm);
      g = full;
      return g;
    }



    template <int dim>
    void
    MouldSolver<dim>::Impl::set_arkode_mass_operations(const bool lumped)
    {
      arkode->mass_times_setup = [this, lumped](const double) {
        // c_p frozen at the temperature at the start of the call
        assemble_ode(&ghosted, t, nullptr, &mass_matrix, nullptr);
        if (lumped)
          {
            // The nodal capacities are diagonal per cell, but hanging-node
            // condensation C^T D C couples a hanging node's parents. Its row
            // sums C^T D 1 (the constraint weights sum to one) keep the
            // matrix diagonal and the stored energy sum_i d_i e(T_i) that the
            // lumped stored_energy() reports; constrained rows keep their
            // positive placeholder (their right-hand side is zero).
            VectorType ones(owned, comm);
            ones = 1.;
            mass_matrix.vmult(mass_diagonal, ones);
            mass_matrix           = 0.;
            inverse_mass_diagonal = mass_diagonal;
            bool positive         = true;
            for (const auto i : owned)
              {
                const double d = mass_diagonal[i];
                positive       = positive && d > 0.;
                mass_matrix.set(i, i, d);
                inverse_mass_diagonal[i] = d > 0. ? 1. / d : 0.;
              }
            mass_matrix.compress(VectorOperation::insert);
            inverse_mass_diagonal.compress(VectorOperation::insert);
            if (Utilities::MPI::logical_or(!positive, comm))
              {
                // (an exception must not cross SUNDIALS' C frames)
                arkode_error = "the lumped mass matrix has a non-positive "
                               "capacity at a degree of freedom";
                return -1;
              }
          }
        return 0;
      };
      arkode->mass_times_vector =
        [this, lumped](const double, const VectorType &v, VectorType &Mv) {
          if (lumped)
            {
              Mv = v;
              Mv.scale(mass_diagonal);
            }
          else
            mass_matrix.vmult(Mv, v);
          return 0;
        };
      arkode->solve_mass =
        [this, lumped](SUNDIALS::SundialsOperator<VectorType> &,
                       SUNDIALS::SundialsPreconditioner<VectorType> &,
                       VectorType       &x,
                       const VectorType &b,
                       double) {
          if (lumped)
            {
              // a diagonal mass: the solve is a division
              x = b;
              x.scale(inverse_mass_diagonal);
              return 0;
            }
          // SUNDIALS' tolerance is a weighted norm of a residual in units
          // other than b's; CG to the solver's own relative tolerance is
          // both safe and cheap here.
          x = 0.;
          if (b.l2_norm() == 0.)
            return 0;
          SolverControl control(2000, settings.linear_tolerance * b.l2_norm());
          SolverCG<VectorType>              cg(control);
          PETScWrappers::PreconditionJacobi jacobi(mass_matrix);
          try
            {
              cg.solve(mass_matrix, x, b, jacobi);
            }
          catch (const std::exception &)
            {
              return 1; // recoverable: ARKODE retries with a smaller step
            }
          return 0;
        };
    }



    template <int dim>
    void
    MouldSolver<dim>::Impl::set_arkode_jacobian_operations()
    {
      arkode->jacobian_times_setup =
        [this](const double time, const VectorType &y, const VectorType &) {
          const VectorType g = arkode_ghosted_state(time, y);
          assemble_ode(&g, time, nullptr, nullptr, &stiffness_matrix);
          return 0;
        };
      arkode->jacobian_times_vector = [this](const VectorType &v,
                                             VectorType       &Jv,
                                             const double,
                                             const VectorType &,
                                             const VectorType &) {
        stiffness_matrix.vmult(Jv, v);
        Jv *= -1.;
        return 0;
      };
      arkode->jacobian_preconditioner_setup = [this](const double      time,
                                                     const VectorType &y,
                                                     const VectorType &,
                                                     const int,
                                                     int         &jcur,
                                                     const double gamma) {
        const VectorType g = arkode_ghosted_state(time, y);
        assemble_ode(&g, time, nullptr, nullptr, &matrix);
        matrix *= gamma;
        matrix.add(1., mass_matrix);
        amg = std::make_unique<PETScWrappers::PreconditionBoomerAMG>();
        PETScWrappers::PreconditionBoomerAMG::AdditionalData amg_data;
        amg_data.symmetric_operator = true;
        amg_data.strong_threshold   = settings.amg_strong_threshold;
        amg->initialize(matrix, amg_data);
        jcur = 1;
        return 0;
      };
      arkode->jacobian_preconditioner_solve = [this](const double,
                                                     const VectorType &,
                                                     const VectorType &,
                                                     const VectorType &r,
                                                     VectorType       &z,
                                                     const double,
                                                     const double,
                                                     const int) {
        amg->vmult(z, r);
        return 0;
      };
      arkode->solve_linearized_system =
        [this](SUNDIALS::SundialsOperator<VectorType>       &op,
               SUNDIALS::SundialsPreconditioner<VectorType> &prec,
               VectorType                                   &x,
               const VectorType                             &b,
               double) {
          x = 0.;
          if (b.l2_norm() == 0.)
            return 0;
          SolverControl control(2000, settings.linear_tolerance * b.l2_norm());
          SolverCG<VectorType> cg(control);
          try
            {
              cg.solve(op, x, b, prec);
            }
          catch (const std::exception &)
            {
              return 1;
            }
          last_cg = control.last_step();
          return 0;
        };
    }



    // Explicit instantiation of the members defined here.
    // clang-format off
#define SPHCAST_INSTANTIATE(dim)                                                \
  template void MouldSolver<dim>::Impl::advance_theta(const double);            \
  template std::vector<double>                                                  \
  MouldSolver<dim>::Impl::response_at_samples(const std::vector<double> &,      \
                                              const double);                    \
  template void MouldSolver<dim>::Impl::advance_arkode(const double);           \
  template void MouldSolver<dim>::Impl::build_arkode();                         \
  template VectorType                                                           \
  MouldSolver<dim>::Impl::arkode_ghosted_state(const double,                    \
                                               const VectorType &) const;       \
  template void MouldSolver<dim>::Impl::set_arkode_mass_operations(const bool); \
  template void MouldSolver<dim>::Impl::set_arkode_jacobian_operations();

    SPHCAST_INSTANTIATE(2)
    SPHCAST_INSTANTIATE(3)
#undef SPHCAST_INSTANTIATE
    // clang-format on
  } // namespace fem
} // namespace sphcast
