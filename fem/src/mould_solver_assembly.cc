// MouldSolver assembly: the theta scheme's residual and Jacobian, ARKODE's
// right-hand side, mass and stiffness, the linear solve, and the stored
// energy and its change.
#include "mould_solver_impl.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>

namespace sphcast
{
  namespace fem
  {
    using namespace dealii;
    using internal::BoundaryState;
    using internal::MatrixType;
    using internal::VectorType;



    template <int dim>
    std::pair<double, double>
    MouldSolver<dim>::Impl::assemble_theta(
      const VectorType                &T,
      const VectorType                &T_old,
      const double                     dt,
      const AffineConstraints<double> &constraints,
      VectorType                      &rhs,
      MatrixType                      *A)
    {
      const double theta = settings.theta;
      const double t_new = t + dt;
      const double t_mid = t + 0.5 * dt;
      rhs                = 0.;
      if (A)
        *A = 0.;

      CellEvaluators     evaluators(*this, static_cast<bool>(source));
      FEValues<dim>     &fe_values = evaluators.values;
      FEValues<dim>     &fe_mass   = evaluators.mass;
      FEFaceValues<dim> &fe_face   = evaluators.face;
      const unsigned int n         = fe.n_dofs_per_cell();
      FullMatrix<double> cell_matrix(n, n);
      Vector<double>     cell_rhs(n);
      std::vector<types::global_dof_index> dofs(n);
      std::vector<double>                  Tq(cell_quadrature.size()),
        Toq(cell_quadrature.size()), Tm(mass_quadrature.size()),
        Tom(mass_quadrature.size());
      std::vector<Tensor<1, dim>> gTq(cell_quadrature.size()),
        gToq(cell_quadrature.size());

      // boundary states at both ends of the step, per condition
      std::vector<BoundaryState> state_new(conditions.size()),
        state_old(conditions.size());
      for (unsigned int c = 0; c < conditions.size(); ++c)
        {
          state_new[c] = boundary_state(c, t_new, t_mid);
          state_old[c] = boundary_state(c, t, t_mid);
        }

      double boundary_heat = 0., source_heat = 0.;
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fe_values.reinit(cell);
            fe_mass.reinit(cell);
            cell_rhs = 0.;
            if (A)
              cell_matrix = 0.;
            const MouldMaterial &m =
              settings.materials[material_of_id[cell->material_id()]].second;
            const double rho = m.density;

            // conduction and sources at the Gauss points
            fe_values.get_function_values(T, Tq);
            fe_values.get_function_values(T_old, Toq);
            fe_values.get_function_gradients(T, gTq);
            fe_values.get_function_gradients(T_old, gToq);
            for (unsigned int q = 0; q < cell_quadrature.size(); ++q)
              {
                const double         JxW = fe_values.JxW(q);
                const double         k   = m.conductivity.value(Tq[q]);
                const Tensor<1, dim> flux =
                  dt * (theta * k * gTq[q] +
                        (1. - theta) * m.conductivity.value(Toq[q]) * gToq[q]);
                double src = 0.;
                if (source)
                  {
                    const dealii::Point<dim> &x = fe_values.quadrature_point(q);
                    src = dt * (theta * source(x, t_new) +
                                (1. - theta) * source(x, t));
                    source_heat += src * JxW;
                  }
                for (unsigned int i = 0; i < n; ++i)
                  {
                    const auto &g_i = fe_values.shape_grad(i, q);
                    cell_rhs(i) +=
                      (src * fe_values.shape_value(i, q) - flux * g_i) * JxW;
                    if (A)
                      for (unsigned int j = 0; j < n; ++j)
                        cell_matrix(i, j) +=
                          dt * theta * k * (g_i * fe_values.shape_grad(j, q)) *
                          JxW;
                  }
              }

            // The energy change at the mass quadrature, the same points that
            // stored_energy() sums: the residual's rows then add up to the
            // change of the reported stored energy exactly, and lumped (nodal)
            // points make the capacity matrix diagonal.
            fe_mass.get_function_values(T, Tm);
            fe_mass.get_function_values(T_old, Tom);
            for (unsigned int q = 0; q < mass_quadrature.size(); ++q)
              {
                const double JxW = fe_mass.JxW(q);
                const double de = rho * m.specific_energy_change(Tom[q], Tm[q]);
                const double cap = rho * m.specific_heat.value(Tm[q]);
                for (unsigned int i = 0; i < n; ++i)
                  {
                    const double phi_i = fe_mass.shape_value(i, q);
                    cell_rhs(i) -= de * phi_i * JxW;
                    if (A)
                      for (unsigned int j = 0; j < n; ++j)
                        cell_matrix(i, j) +=
                          cap * phi_i * fe_mass.shape_value(j, q) * JxW;
                  }
              }

            boundary_heat += add_boundary_terms(cell,
                                                state_new,
                                                T,
                                                dt * theta,
                                                state_old,
                                                &T_old,
                                                dt * (1. - theta),
                                                1.,
                                                fe_face,
                                                cell_rhs,
                                                A ? &cell_matrix : nullptr);

            cell->get_dof_indices(dofs);
            if (A)
              constraints.distribute_local_to_global(
                cell_matrix, cell_rhs, dofs, *A, rhs);
            else
              constraints.distribute_local_to_global(cell_rhs, dofs, rhs);
          }
      if (A)
        A->compress(VectorOperation::add);
      rhs.compress(VectorOperation::add);
      return {Utilities::MPI::sum(boundary_heat, comm),
              Utilities::MPI::sum(source_heat, comm)};
    }



    template <int dim>
    double
    MouldSolver<dim>::Impl::assemble_ode(const VectorType *T,
                                         const double      time,
                                         VectorType       *f,
                                         MatrixType       *M,
                                         MatrixType       *K)
    {
      // f = -K(T) T + F(t, T); rows of constrained DoFs stay zero (their
      // values are imposed, not integrated).
      if (f)
        *f = 0.;
      if (M)
        *M = 0.;
      if (K)
        *K = 0.;
      CellEvaluators     evaluators(*this, static_cast<bool>(source));
      FEValues<dim>     &fe_values = evaluators.values;
      FEValues<dim>     &fe_mass   = evaluators.mass;
      FEFaceValues<dim> &fe_face   = evaluators.face;
      const unsigned int n         = fe.n_dofs_per_cell();
      FullMatrix<double> cell_M(n, n), cell_K(n, n);
      Vector<double>     cell_f(n);
      std::vector<types::global_dof_index> dofs(n);
      std::vector<double>                  Tq(cell_quadrature.size()),
        Tm(mass_quadrature.size());
      std::vector<Tensor<1, dim>> gTq(cell_quadrature.size());
      std::vector<BoundaryState>  state(conditions.size());
      for (unsigned int c = 0; c < conditions.size(); ++c)
        state[c] = boundary_state(c, time, time);
      double boundary_rate = 0.;
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fe_values.reinit(cell);
            cell_M = 0.;
            cell_K = 0.;
            cell_f = 0.;
            const MouldMaterial &m =
              settings.materials[material_of_id[cell->material_id()]].second;
            fe_values.get_function_values(*T, Tq);
            fe_values.get_function_gradients(*T, gTq);
            for (unsigned int q = 0; q < cell_quadrature.size(); ++q)
              {
                const double JxW = fe_values.JxW(q);
                const double k   = m.conductivity.value(Tq[q]);
                const double src =
                  source ? source(fe_values.quadrature_point(q), time) : 0.;
                for (unsigned int i = 0; i < n; ++i)
                  {
                    const double phi_i = fe_values.shape_value(i, q);
                    const auto  &g_i   = fe_values.shape_grad(i, q);
                    cell_f(i) += (src * phi_i - k * (gTq[q] * g_i)) * JxW;
                    if (K)
                      for (unsigned int j = 0; j < n; ++j)
                        cell_K(i, j) +=
                          k * (g_i * fe_values.shape_grad(j, q)) * JxW;
                  }
              }
            // capacity at the mass quadrature, as in the theta scheme
            if (M)
              {
                fe_mass.reinit(cell);
                fe_mass.get_function_values(*T, Tm);
                for (unsigned int q = 0; q < mass_quadrature.size(); ++q)
                  {
                    const double cap = m.density * m.specific_heat.value(Tm[q]);
                    for (unsigned int i = 0; i < n; ++i)
                      for (unsigned int j = 0; j < n; ++j)
                        cell_M(i, j) += cap * fe_mass.shape_value(i, q) *
                                        fe_mass.shape_value(j, q) *
                                        fe_mass.JxW(q);
                  }
              }
            boundary_rate += add_boundary_terms(cell,
                                                state,
                                                *T,
                                                1.,
                                                state,
                                                nullptr,
                                                0.,
                                                1. / arkode_dt,
                                                fe_face,
                                                cell_f,
                                                K ? &cell_K : nullptr);
            cell->get_dof_indices(dofs);
            if (f)
              homogeneous.distribute_local_to_global(cell_f, dofs, *f);
            if (M)
              homogeneous.distribute_local_to_global(cell_M, dofs, *M);
            if (K)
              homogeneous.distribute_local_to_global(cell_K, dofs, *K);
          }
      if (f)
        f->compress(VectorOperation::add);
      if (M)
        M->compress(VectorOperation::add);
      if (K)
        K->compress(VectorOperation::add);
      return Utilities::MPI::sum(boundary_rate, comm);
    }



    template <int dim>
    unsigned int
    MouldSolver<dim>::Impl::solve(const MatrixType &A,
                                  VectorType       &x,
                                  const VectorType &b,
                                  const bool        rebuild_amg,
                                  const double      relative_tolerance)
    {
      if (rebuild_amg || !amg)
        {
          amg = std::make_unique<PETScWrappers::PreconditionBoomerAMG>();
          PETScWrappers::PreconditionBoomerAMG::AdditionalData data;
          data.symmetric_operator = true;
          data.strong_threshold   = settings.amg_strong_threshold;
          amg->initialize(A, data);
        }
      x                 = 0.;
      const double norm = b.l2_norm();
      if (norm == 0.)
        return 0;
      // deal.II's CG rather than PETSc's: PETSc's CG tests the
      // preconditioned residual, whose units (K) differ from those of the
      // right-hand side (J), so a relative tolerance on it means nothing.
      const double         tolerance = relative_tolerance > 0. ?
                                         relative_tolerance :
                                         settings.linear_tolerance;
      SolverControl        control(5000, tolerance * norm);
      SolverCG<VectorType> cg(control);
      cg.solve(A, x, b, *amg);
      return control.last_step();
    }



    template <int dim>
    double
    MouldSolver<dim>::Impl::stored_energy(const VectorType &T) const
    {
      FEValues<dim>       fe_values(mapping,
                              fe,
                              mass_quadrature,
                              update_values | update_JxW_values);
      std::vector<double> Tq(mass_quadrature.size());
      double              energy = 0.;
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fe_values.reinit(cell);
            fe_values.get_function_values(T, Tq);
            const MouldMaterial &m =
              settings.materials[material_of_id[cell->material_id()]].second;
            for (unsigned int q = 0; q < mass_quadrature.size(); ++q)
              energy += m.density * m.specific_energy(Tq[q]) * fe_values.JxW(q);
          }
      return Utilities::MPI::sum(energy, comm);
    }



    template <int dim>
    double
    MouldSolver<dim>::Impl::stored_energy_change(const VectorType &T_new,
                                                 const VectorType &T_old) const
    {
      FEValues<dim>       fe_values(mapping,
                              fe,
                              mass_quadrature,
                              update_values | update_JxW_values);
      std::vector<double> Tn(mass_quadrature.size()),
        To(mass_quadrature.size());
      double change = 0.;
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fe_values.reinit(cell);
            fe_values.get_function_values(T_new, Tn);
            fe_values.get_function_values(T_old, To);
            const MouldMaterial &m =
              settings.materials[material_of_id[cell->material_id()]].second;
            for (unsigned int q = 0; q < mass_quadrature.size(); ++q)
              change += m.density * m.specific_energy_change(To[q], Tn[q]) *
                        fe_values.JxW(q);
          }
      return Utilities::MPI::sum(change, comm);
    }



    // Explicit instantiation of the members defined here.
    // clang-format off
#define SPHCAST_INSTANTIATE(dim)                                            \
  template std::pair<double, double>                                        \
  MouldSolver<dim>::Impl::assemble_theta(const VectorType &,                \
                                         const VectorType &,                \
                                         const double,                      \
                                         const AffineConstraints<double> &, \
                                         VectorType &,                      \
                                         MatrixType *);                     \
  template double                                                           \
  MouldSolver<dim>::Impl::assemble_ode(const VectorType *,                  \
                                       const double,                        \
                                       VectorType *,                        \
                                       MatrixType *,                        \
                                       MatrixType *);                       \
  template unsigned int                                                     \
  MouldSolver<dim>::Impl::solve(const MatrixType &,                         \
                                VectorType &,                               \
                                const VectorType &,                         \
                                const bool,                                 \
                                const double);                              \
  template double                                                           \
  MouldSolver<dim>::Impl::stored_energy(const VectorType &) const;          \
  template double                                                           \
  MouldSolver<dim>::Impl::stored_energy_change(const VectorType &,          \
                                               const VectorType &) const;

    SPHCAST_INSTANTIATE(2)
    SPHCAST_INSTANTIATE(3)
#undef SPHCAST_INSTANTIATE
    // clang-format on
  } // namespace fem
} // namespace sphcast
