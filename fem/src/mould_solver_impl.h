#ifndef sphcast_fem_mould_solver_impl_h
#define sphcast_fem_mould_solver_impl_h

// Internal to sphcast_fem: the state and the pieces of MouldSolver, whose
// definitions are split by concern over mould_solver.cc (the facade, probes,
// output, checkpoints), mould_solver_setup.cc (mesh, DoFs, interface, point
// location, refinement), mould_solver_boundaries.cc (boundary conditions),
// mould_solver_assembly.cc (residuals, Jacobians, energies, the linear
// solve) and mould_solver_time_stepping.cc (theta scheme and ARKODE). Each
// instantiates its own members for dim = 2 and 3.
#include "mould_mesh.h"

#include <array>
#include <cstdint>
#include <deal.II/base/index_set.h>
#include <deal.II/base/point.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/petsc_precondition.h>
#include <deal.II/lac/petsc_sparse_matrix.h>
#include <deal.II/lac/petsc_vector.h>
#include <deal.II/lac/vector.h>
#include <deal.II/sundials/arkode.h>
#include <functional>
#include <memory>
#include <sphcast/fem/mould_solver.h>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace sphcast
{
  namespace fem
  {
    namespace internal
    {
      /// The distributed vector of the mould solver.
      using VectorType = dealii::PETScWrappers::MPI::Vector;
      /// The distributed matrix of the mould solver.
      using MatrixType = dealii::PETScWrappers::MPI::SparseMatrix;

      /// Stefan-Boltzmann constant [W/(m^2 K^4)] (CODATA 2018, exact).
      constexpr double stefan_boltzmann = 5.670374419e-8;

      /// One boundary condition evaluated at one instant: what the face
      /// loops need to form the flux and its derivative.
      struct BoundaryState
      {
        BoundaryType type = BoundaryType::adiabatic;
        /// Ambient, coolant, melt or prescribed temperature [K].
        double temperature = 0.;
        /// Prescribed flux [W/m^2].
        double flux = 0.;
        /// Heat-transfer coefficient [W/(m^2 K)].
        double h = 0.;
        /// Emissivity [-].
        double emissivity = 0.;

        /// Heat flux into the mould at surface temperature @p T [W/m^2].
        double
        heat_flux(const double T) const
        {
          switch (type)
            {
              case BoundaryType::heat_flux:
                return flux;
              case BoundaryType::adiabatic:
              case BoundaryType::temperature:
                return 0.;
                default: {
                  const double Ta = temperature;
                  return h * (Ta - T) + emissivity * stefan_boltzmann *
                                          (Ta * Ta * Ta * Ta - T * T * T * T);
                }
            }
        }

        /// -d(heat_flux)/dT [W/(m^2 K)], >= 0.
        double
        heat_flux_derivative(const double T) const
        {
          if (type == BoundaryType::heat_flux ||
              type == BoundaryType::adiabatic ||
              type == BoundaryType::temperature)
            return 0.;
          return h + 4. * emissivity * stefan_boltzmann * T * T * T;
        }
      };

    } // namespace internal



    /// The state of MouldSolver<dim> and its pieces.
    template <int dim>
    class MouldSolver<dim>::Impl
    {
    public:
      /**
       * Read or generate the mesh, assign materials and boundary conditions,
       * distribute the degrees of freedom, set the initial temperature and
       * find the interface points and probes (mould_solver_setup.cc).
       */
      Impl(const MouldSettings &settings, MPI_Comm comm);

      // --- set-up (mould_solver_setup.cc) ---

      /// Fill material_of_id from the settings' assignment; throws InputError
      /// for a group the mesh lacks or cells left without a material.
      void
      assign_materials();

      /**
       * Fill conditions, condition_of_boundary and is_cavity from the
       * settings' boundary conditions, the cavity condition and die cycling;
       * throws InputError for a group the mesh lacks or a boundary with two
       * conditions.
       */
      void
      assign_boundaries();

      /// Distribute the DoFs, build the constraints (hanging nodes; the
      /// homogeneous set also with the prescribed-temperature DoFs), the
      /// sparsity pattern, the matrices and the vectors.
      void
      setup_dofs();

      /// List the interface points (face quadrature points of the cavity
      /// faces) in an order that does not depend on the partition.
      void
      build_interface();

      /// Locate the probes (InputError for one outside the mould) and the
      /// coupling's sample points.
      void
      locate_probes();

      /// Adapt the mesh (Kelly indicator) and move the solution to it.
      void
      refine();

      /// Where a probe or sample point lies, on the rank that owns it.
      struct ProbeLocation
      {
        /// Whether this rank evaluates the point.
        bool local = false;
        /// The cell that holds it.
        typename dealii::DoFHandler<dim>::active_cell_iterator cell;
        /// Its reference coordinates in that cell.
        dealii::Point<dim> reference;
        /// The cell's DoFs and their shape values at the point: the mould
        /// does not move, so the interpolation weights are computed once
        /// (an FEValues object per point and per call cost the coupling
        /// ~10 ms per coupling step for a thousand wall particles).
        std::vector<dealii::types::global_dof_index> dofs;
        std::vector<double>                          weights;
      };

      /**
       * Where each point lies: the owning rank gets the cell and reference
       * coordinates. A point outside the mesh gets the nearest cell when
       * @p allow_outside, else its index is returned in @p outside.
       */
      std::vector<ProbeLocation>
      locate(const std::vector<dealii::Point<dim>> &points,
             const bool                             allow_outside,
             std::vector<unsigned int>             &outside) const;

      /// Temperature (or, with @p conductivity, k(T)) at located points.
      std::vector<double>
      evaluate(const std::vector<ProbeLocation> &where,
               const bool                        conductivity,
               const internal::VectorType       *field = nullptr) const;

      // --- boundary data (mould_solver_boundaries.cc) ---

      /**
       * Condition @p condition (-1: adiabatic) evaluated at time @p t, with
       * die cycling in the phase that holds at @p t_mid (the middle of the
       * step).
       */
      internal::BoundaryState
      boundary_state(const int    condition,
                     const double t,
                     const double t_mid) const;

      /// Whether the boundary data change the matrix in time (die cycling,
      /// a time-dependent heat-transfer coefficient).
      bool
      boundaries_time_dependent() const;

      /// Put the prescribed temperatures at time @p t into @p v and resolve
      /// hanging nodes.
      void
      apply_dirichlet(internal::VectorType &v, const double t) const;

      /**
       * The boundary terms of @p cell's boundary faces, for both time
       * schemes: the heat through each face, `weight_new q(T_new) +
       * weight_old q(T_old)` integrated against phi_i, into @p cell_rhs,
       * and, when @p cell_matrix is given, `weight_new (-dq/dT)` against
       * phi_i phi_j. Cavity faces with pending coupled heat take that heat
       * times @p pending_scale instead. The theta scheme passes dt theta and
       * dt (1 - theta) (joules), ARKODE 1 and 0 (watts). Returns the heat
       * added (the sum of the added entries).
       */
      double
      add_boundary_terms(
        const typename dealii::DoFHandler<dim>::active_cell_iterator &cell,
        const std::vector<internal::BoundaryState>                   &state_new,
        const internal::VectorType                                   &T_new,
        const double                                weight_new,
        const std::vector<internal::BoundaryState> &state_old,
        const internal::VectorType                 *T_old,
        const double                                weight_old,
        const double                                pending_scale,
        dealii::FEFaceValues<dim>                  &fe_face,
        dealii::Vector<double>                     &cell_rhs,
        dealii::FullMatrix<double>                 *cell_matrix) const;

      /**
       * Add the interface heat @p heat (per interface point, global order;
       * the coupled heat pending by default) on face @p f of @p cell, times
       * @p scale (1: joules for the theta scheme, 1/dt: watts for ARKODE),
       * to @p cell_rhs as `Q_p phi_i(x_p)`, which sums to Q_p over i.
       * Returns the total added.
       */
      double
      add_pending_heat(
        const typename dealii::DoFHandler<dim>::active_cell_iterator &cell,
        const unsigned int                                            f,
        dealii::FEFaceValues<dim>                                    &fe_face,
        const double                                                  scale,
        dealii::Vector<double>                                       &cell_rhs,
        const std::vector<double> *heat = nullptr) const;

      // --- assembly (mould_solver_assembly.cc) ---

      /// The evaluators one cell's assembly needs, for both time schemes:
      /// the volume terms, the heat capacity at the mass quadrature (nodal
      /// when lumped) and the boundary faces.
      struct CellEvaluators
      {
        /// With @p with_points the volume evaluator also gives the
        /// quadrature points (for a heat source).
        CellEvaluators(const Impl &s, const bool with_points)
          : values(s.mapping,
                   s.fe,
                   s.cell_quadrature,
                   dealii::update_values | dealii::update_gradients |
                     dealii::update_JxW_values |
                     (with_points ? dealii::update_quadrature_points :
                                    dealii::update_default))
          , mass(s.mapping,
                 s.fe,
                 s.mass_quadrature,
                 dealii::update_values | dealii::update_JxW_values)
          , face(s.mapping,
                 s.fe,
                 s.face_quadrature,
                 dealii::update_values | dealii::update_JxW_values)
        {}
        dealii::FEValues<dim>     values;
        dealii::FEValues<dim>     mass;
        dealii::FEFaceValues<dim> face;
      };

      /**
       * Theta-step residual -R (into @p rhs, condensed with @p constraints)
       * and, when @p matrix is given, its Jacobian, at the iterate @p T for
       * the step t -> t + dt from @p T_old. Returns the heat that crossed
       * the non-Dirichlet boundaries and the source heat in the step
       * (global sums).
       */
      std::pair<double, double>
      assemble_theta(const internal::VectorType              &T,
                     const internal::VectorType              &T_old,
                     const double                             dt,
                     const dealii::AffineConstraints<double> &constraints,
                     internal::VectorType                    &rhs,
                     internal::MatrixType                    *matrix);

      /**
       * ARKODE pieces at state @p T (ghosted) and time @p t: f = -K T + F into
       * @p f; optionally M (c_p at @p T) and the Jacobian K + R. Returns the
       * heat-flow rate through the boundaries [W] (global sum).
       */
      double
      assemble_ode(const internal::VectorType *T,
                   const double                t,
                   internal::VectorType       *f,
                   internal::MatrixType       *mass,
                   internal::MatrixType       *stiffness);

      /// Solve A x = b by CG with BoomerAMG (rebuilt when @p rebuild_amg or
      /// missing); returns the iterations.
      unsigned int
      solve(const internal::MatrixType &A,
            internal::VectorType       &x,
            const internal::VectorType &b,
            const bool                  rebuild_amg,
            double                      relative_tolerance = 0.);

      /// The integral of rho e(T) at the mass quadrature [J].
      double
      stored_energy(const internal::VectorType &T) const;

      /**
       * The integral of rho (e(T_new) - e(T_old)) at the mass quadrature
       * [J], each point's change integrated directly over its own short
       * interval: a sum of small terms, without the cancellation of
       * stored_energy(T_new) - stored_energy(T_old).
       */
      double
      stored_energy_change(const internal::VectorType &T_new,
                           const internal::VectorType &T_old) const;

      // --- time stepping (mould_solver_time_stepping.cc) ---

      /// MouldSolver::sample_response().
      std::vector<double>
      response_at_samples(const std::vector<double> &heat_joules,
                          double                     relative_tolerance);

      /// One theta step of @p dt [s], iterated to convergence for nonlinear
      /// materials or radiation; updates the heat accumulators.
      void
      advance_theta(const double dt);

      /// One coupling step of @p dt [s] with ARKODE (restarted when what it
      /// integrates changed); updates the heat accumulators.
      void
      advance_arkode(const double dt);

      /// A new ARKODE integrator from the current time and state, with the
      /// operations below.
      void
      build_arkode();

      /// The ghosted full state behind ARKODE's @p y at @p time: the
      /// prescribed temperatures and hanging-node values imposed.
      internal::VectorType
      arkode_ghosted_state(const double                time,
                           const internal::VectorType &y) const;

      /// ARKODE's mass operations (capacity frozen at the start of the
      /// call; diagonal when @p lumped).
      void
      set_arkode_mass_operations(const bool lumped);

      /// ARKODE's Jacobian, its AMG preconditioner and the CG solve of the
      /// linearised system.
      void
      set_arkode_jacobian_operations();

      MPI_Comm                                          comm;
      MouldSettings                                     settings;
      dealii::parallel::distributed::Triangulation<dim> tria;
      dealii::FE_Q<dim>                                 fe;
      dealii::DoFHandler<dim>                           dof_handler;
      dealii::MappingQ1<dim>                            mapping;
      dealii::QGauss<dim>                               cell_quadrature;
      /// Quadrature of the capacity term, e(T) and the stored energy:
      /// Gauss-Lobatto at the support points of FE_Q (lumped) or the cell
      /// quadrature (consistent).
      dealii::Quadrature<dim> mass_quadrature;
      dealii::QGauss<dim - 1> face_quadrature;
      MouldMeshNames          mesh_names;

      /// Material id -> index into settings.materials.
      std::vector<int> material_of_id;
      /// Conditions: the settings' boundaries, then the cavity condition.
      std::vector<MouldBoundary> conditions;
      /// Index of the cavity condition in `conditions`, or -1.
      int cavity_condition = -1;
      /// Boundary id -> condition index (-1: adiabatic).
      std::vector<int> condition_of_boundary;
      /// Boundary id -> whether it is a cavity boundary.
      std::vector<bool> is_cavity;
      bool              linear_materials = true;
      bool              has_radiation    = false;
      bool              has_dirichlet    = false;

      dealii::IndexSet                  owned, relevant;
      dealii::AffineConstraints<double> hanging, homogeneous;
      /// Owned Dirichlet DoFs and their condition.
      std::vector<std::pair<dealii::types::global_dof_index, int>>
        dirichlet_dofs;

      internal::MatrixType                                          matrix;
      std::unique_ptr<dealii::PETScWrappers::PreconditionBoomerAMG> amg;
      bool   matrix_valid  = false;
      double matrix_dt     = -1.;
      bool   matrix_heated = false;

      internal::VectorType solution; // owned
      internal::VectorType ghosted;  // relevant
      internal::VectorType old_ghosted;

      double t            = 0.;
      double inflow       = 0.;
      double source_total = 0.;
      double remap_energy = 0.;
      /// Stored-energy change of the last step, directly summed [J].
      double        step_energy    = 0.;
      unsigned int  last_cg        = 0;
      unsigned int  last_nonlinear = 0;
      unsigned long n_steps        = 0;
      std::function<double(const dealii::Point<dim> &, double)> source;

      // coupling interface
      std::vector<std::array<double, dim>> if_points, if_normals;
      std::vector<double>                  if_weights;
      /// (active cell index, face) -> global index of its first point.
      std::unordered_map<std::uint64_t, unsigned int> if_first;
      /// Global indices of this rank's points, in local order.
      std::vector<unsigned int> if_local_global;
      std::vector<double>       pending_heat;
      bool                      heat_pending = false;

      // probes and coupling samples
      std::vector<ProbeLocation>      probes;
      std::vector<dealii::Point<dim>> sample_points;
      std::vector<ProbeLocation>      samples;

      // ARKODE
      std::unique_ptr<dealii::SUNDIALS::ARKode<internal::VectorType>> arkode;
      internal::MatrixType mass_matrix, stiffness_matrix;
      /// Lumped mass: the diagonal of mass_matrix and its inverse (for
      /// mass_times_vector and solve_mass).
      internal::VectorType mass_diagonal, inverse_mass_diagonal;
      double               arkode_dt        = 0.;
      bool                 arkode_started   = false;
      bool                 heat_was_pending = false;
      /// The last error ARKODE reported (deal.II only asserts on them in
      /// debug builds, so a release build would go on with a stale state).
      std::string arkode_error;
    };
  } // namespace fem
} // namespace sphcast

#endif
