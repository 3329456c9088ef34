// The mould heat-conduction solver: distributed Lagrange finite elements,
// theta scheme on the specific energy or SUNDIALS ARKODE, PETSc CG with
// BoomerAMG.
#include "mould_mesh.h"

#include <algorithm>
#include <arkode/arkode_arkstep.h>
#include <cmath>
#include <deal.II/base/index_set.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/utilities.h>
#include <deal.II/distributed/grid_refinement.h>
#include <deal.II/distributed/solution_transfer.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/petsc_precondition.h>
#include <deal.II/lac/petsc_solver.h>
#include <deal.II/lac/petsc_sparse_matrix.h>
#include <deal.II/lac/petsc_vector.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/error_estimator.h>
#include <deal.II/numerics/vector_tools.h>
#include <deal.II/sundials/arkode.h>
#include <fstream>
#include <limits>
#include <numeric>
#include <sphcast/common/atomic_file.h>
#include <sphcast/common/input_error.h>
#include <sphcast/fem/mould_solver.h>
#include <stdexcept>
#include <unordered_map>

namespace sphcast
{
  namespace fem
  {
    namespace
    {
      using namespace dealii;
      using VectorType = PETScWrappers::MPI::Vector;
      using MatrixType = PETScWrappers::MPI::SparseMatrix;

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

    } // namespace



    template <int dim>
    class MouldSolver<dim>::Impl
    {
    public:
      Impl(const MouldSettings &settings, MPI_Comm comm);

      void
      setup_dofs();
      void
      build_interface();
      void
      locate_probes();
      void
      build_arkode();

      BoundaryState
      boundary_state(const int    condition,
                     const double t,
                     const double t_mid) const;
      bool
      boundaries_time_dependent() const;

      /// Put the prescribed temperatures at time @p t into @p v and resolve
      /// hanging nodes.
      void
      apply_dirichlet(VectorType &v, const double t) const;

      /**
       * Theta-step residual -R (into @p rhs, condensed with @p constraints)
       * and, when @p matrix is given, its Jacobian, at the iterate @p T for
       * the step t -> t + dt from @p T_old. Returns the heat that crossed
       * the non-Dirichlet boundaries and the source heat in the step
       * (global sums).
       */
      std::pair<double, double>
      assemble_theta(const VectorType                &T,
                     const VectorType                &T_old,
                     const double                     dt,
                     const AffineConstraints<double> &constraints,
                     VectorType                      &rhs,
                     MatrixType                      *matrix);

      /**
       * ARKODE pieces at state @p T (ghosted) and time @p t: f = -K T + F into
       * @p f; optionally M (c_p at @p T) and the Jacobian K + R.
       */
      double
      assemble_ode(const VectorType *T,
                   const double      t,
                   VectorType       *f,
                   MatrixType       *mass,
                   MatrixType       *stiffness);

      unsigned int
      solve(const MatrixType &A,
            VectorType       &x,
            const VectorType &b,
            const bool        rebuild_amg);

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
      /// The evaluators one cell's assembly needs, for both time schemes:
      /// the volume terms, the heat capacity at the mass quadrature (nodal
      /// when lumped) and the boundary faces.
      struct CellEvaluators
      {
        CellEvaluators(const Impl &s, const bool with_points)
          : values(s.mapping,
                   s.fe,
                   s.cell_quadrature,
                   update_values | update_gradients | update_JxW_values |
                     (with_points ? update_quadrature_points : update_default))
          , mass(s.mapping,
                 s.fe,
                 s.mass_quadrature,
                 update_values | update_JxW_values)
          , face(s.mapping,
                 s.fe,
                 s.face_quadrature,
                 update_values | update_JxW_values)
        {}
        FEValues<dim>     values;
        FEValues<dim>     mass;
        FEFaceValues<dim> face;
      };

      double
      add_boundary_terms(
        const typename DoFHandler<dim>::active_cell_iterator &cell,
        const std::vector<BoundaryState>                     &state_new,
        const VectorType                                     &T_new,
        const double                                          weight_new,
        const std::vector<BoundaryState>                     &state_old,
        const VectorType                                     *T_old,
        const double                                          weight_old,
        const double                                          pending_scale,
        FEFaceValues<dim>                                    &fe_face,
        Vector<double>                                       &cell_rhs,
        FullMatrix<double> *cell_matrix) const;

      /**
       * Add the coupled heat pending on face @p f of @p cell, times
       * @p scale (1: joules for the theta scheme, 1/dt: watts for ARKODE),
       * to @p cell_rhs as `Q_p phi_i(x_p)`, which sums to Q_p over i.
       * Returns the total added.
       */
      double
      add_pending_heat(
        const typename DoFHandler<dim>::active_cell_iterator &cell,
        const unsigned int                                    f,
        FEFaceValues<dim>                                    &fe_face,
        const double                                          scale,
        Vector<double>                                       &cell_rhs) const;

      void
      advance_theta(const double dt);
      void
      advance_arkode(const double dt);
      void
      refine();

      /// The integral of rho e(T) at the mass quadrature [J].
      double
      stored_energy(const VectorType &T) const;

      /**
       * The integral of rho (e(T_new) - e(T_old)) at the mass quadrature
       * [J], each point's change integrated directly over its own short
       * interval: a sum of small terms, without the cancellation of
       * stored_energy(T_new) - stored_energy(T_old).
       */
      double
      stored_energy_change(const VectorType &T_new,
                           const VectorType &T_old) const;

      MPI_Comm                                  comm;
      MouldSettings                             settings;
      parallel::distributed::Triangulation<dim> tria;
      FE_Q<dim>                                 fe;
      DoFHandler<dim>                           dof_handler;
      MappingQ1<dim>                            mapping;
      QGauss<dim>                               cell_quadrature;
      /// Quadrature of the capacity term, e(T) and the stored energy:
      /// Gauss-Lobatto at the support points of FE_Q (lumped) or the cell
      /// quadrature (consistent).
      Quadrature<dim> mass_quadrature;
      QGauss<dim - 1> face_quadrature;
      MouldMeshNames  mesh_names;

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

      IndexSet                  owned, relevant;
      AffineConstraints<double> hanging, homogeneous;
      /// Owned Dirichlet DoFs and their condition.
      std::vector<std::pair<types::global_dof_index, int>> dirichlet_dofs;

      MatrixType                                            matrix;
      std::unique_ptr<PETScWrappers::PreconditionBoomerAMG> amg;
      bool   matrix_valid  = false;
      double matrix_dt     = -1.;
      bool   matrix_heated = false;

      VectorType solution; // owned
      VectorType ghosted;  // relevant
      VectorType old_ghosted;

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
      struct ProbeLocation
      {
        bool                                           local = false;
        typename DoFHandler<dim>::active_cell_iterator cell;
        dealii::Point<dim>                             reference;
        /// The cell's DoFs and their shape values at the point: the mould
        /// does not move, so the interpolation weights are computed once
        /// (an FEValues object per point and per call cost the coupling
        /// ~10 ms per coupling step for a thousand wall particles).
        std::vector<types::global_dof_index> dofs;
        std::vector<double>                  weights;
      };
      std::vector<ProbeLocation>      probes;
      std::vector<dealii::Point<dim>> sample_points;
      std::vector<ProbeLocation>      samples;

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
               const bool                        conductivity) const;

      // ARKODE
      std::unique_ptr<SUNDIALS::ARKode<VectorType>> arkode;
      MatrixType mass_matrix, stiffness_matrix;
      /// Lumped mass: the diagonal of mass_matrix and its inverse (for
      /// mass_times_vector and solve_mass).
      VectorType mass_diagonal, inverse_mass_diagonal;
      double     arkode_dt        = 0.;
      bool       arkode_started   = false;
      bool       heat_was_pending = false;
      /// The last error ARKODE reported (deal.II only asserts on them in
      /// debug builds, so a release build would go on with a stale state).
      std::string arkode_error;
    };



    // ------------------------------------------------------------------
    // setup

    template <int dim>
    MouldSolver<dim>::Impl::Impl(const MouldSettings &s, MPI_Comm comm)
      : comm(comm)
      , settings(s)
      , tria(comm,
             typename Triangulation<dim>::MeshSmoothing(
               Triangulation<dim>::smoothing_on_refinement |
               Triangulation<dim>::smoothing_on_coarsening))
      , fe(s.fe_degree)
      , dof_handler(tria)
      , cell_quadrature(s.fe_degree + 1)
      // FE_Q's support points are the Gauss-Lobatto points, so the
      // (p+1)-point Gauss-Lobatto rule is nodal: phi_i(x_q) = delta_iq, and
      // the capacity matrix comes out diagonal with the rule's weights,
      // all positive (degree 2: Simpson's 1/6, 4/6, 1/6 per direction).
      , mass_quadrature(s.mass_matrix == MassMatrix::lumped ?
                          Quadrature<dim>(QGaussLobatto<dim>(s.fe_degree + 1)) :
                          Quadrature<dim>(QGauss<dim>(s.fe_degree + 1)))
      , face_quadrature(s.fe_degree + 1)
    {
      AssertThrow(s.dim == dim,
                  ExcMessage(
                    "MouldSettings.dim does not match MouldSolver<dim>"));
      mesh_names              = create_mould_mesh<dim>(settings, tria);
      const std::string &file = settings.input_file;

      // materials: every named group the input assigns must exist, and every
      // cell needs a material
      unsigned int max_material = 0;
      for (const auto &cell : tria.active_cell_iterators())
        if (cell->is_locally_owned())
          max_material =
            std::max<unsigned int>(max_material, cell->material_id());
      max_material = Utilities::MPI::max(max_material, comm);
      for (const auto &ids : mesh_names.materials)
        for (const unsigned int id : ids.second)
          max_material = std::max(max_material, id);
      material_of_id.assign(max_material + 1, -1);
      for (unsigned int i = 0; i < settings.materials.size(); ++i)
        {
          const auto &name = settings.materials[i].first;
          const auto  it   = mesh_names.materials.find(name);
          if (it == mesh_names.materials.end())
            {
              std::string allowed;
              for (const auto &m : mesh_names.materials)
                allowed += (allowed.empty() ? "" : ", ") + m.first;
              throw InputError(file,
                               "Mould/Materials/Assignment",
                               "the mesh (" + mesh_names.source +
                                 ") has no material group '" + name + "'",
                               allowed);
            }
          for (const unsigned int id : it->second)
            material_of_id[id] = i;
          linear_materials =
            linear_materials && settings.materials[i].second.is_linear();
        }
      bool unassigned = false;
      for (const auto &cell : tria.active_cell_iterators())
        if (cell->is_locally_owned() && material_of_id[cell->material_id()] < 0)
          unassigned = true;
      if (Utilities::MPI::logical_or(unassigned, comm))
        {
          std::string missing;
          for (const auto &m : mesh_names.materials)
            if (material_of_id[m.second[0]] < 0)
              missing += (missing.empty() ? "" : ", ") + m.first;
          throw InputError(file,
                           "Mould/Materials/Assignment",
                           "mesh cells without a material: " +
                             (missing.empty() ? std::string("unnamed group") :
                                                missing) +
                             " (" + mesh_names.source + ")",
                           "every material group of the mesh assigned");
        }

      // boundaries
      unsigned int max_boundary = 0;
      for (const auto &cell : tria.active_cell_iterators())
        if (cell->is_locally_owned())
          for (const unsigned int f : cell->face_indices())
            if (cell->face(f)->at_boundary())
              max_boundary =
                std::max<unsigned int>(max_boundary,
                                       cell->face(f)->boundary_id());
      max_boundary = Utilities::MPI::max(max_boundary, comm);
      for (const auto &b : mesh_names.boundaries)
        for (const unsigned int id : b.second)
          max_boundary = std::max(max_boundary, id);
      condition_of_boundary.assign(max_boundary + 1, -1);
      is_cavity.assign(max_boundary + 1, false);

      auto ids_of = [&](const std::string &name, const std::string &parameter) {
        const auto it = mesh_names.boundaries.find(name);
        if (it == mesh_names.boundaries.end())
          {
            std::string allowed;
            for (const auto &b : mesh_names.boundaries)
              allowed += (allowed.empty() ? "" : ", ") + b.first;
            throw InputError(file,
                             parameter,
                             "the mesh (" + mesh_names.source +
                               ") has no boundary group '" + name + "'",
                             allowed);
          }
        return it->second;
      };

      conditions = settings.boundaries;
      for (unsigned int c = 0; c < conditions.size(); ++c)
        for (const auto &name : conditions[c].names)
          for (const unsigned int id :
               ids_of(name, conditions[c].parameter_path + "/Name"))
            {
              if (condition_of_boundary[id] >= 0)
                throw InputError(file,
                                 conditions[c].parameter_path + "/Name",
                                 "boundary '" + name +
                                   "' already has a condition");
              condition_of_boundary[id] = c;
            }
      const bool cycling =
        settings.n_cycles > 0 && !settings.cycle_phases.empty();
      if (settings.cavity_condition.type != BoundaryType::adiabatic || cycling)
        {
          MouldBoundary cav = settings.cavity_condition;
          if (cycling)
            cav.type = BoundaryType::convection;
          cavity_condition = conditions.size();
          conditions.push_back(cav);
        }
      for (const auto &name : settings.cavity_boundaries)
        {
          // Without a cavity condition a mesh may lack the cavity (a mould
          // studied on its own); with one, the cavity must be there.
          if (cavity_condition < 0 && mesh_names.boundaries.count(name) == 0)
            continue;
          for (const unsigned int id :
               ids_of(name,
                      cavity_condition >= 0 ?
                        settings.cavity_condition.parameter_path +
                          " (Mould/Cavity boundaries)" :
                        std::string("Mould/Cavity boundaries")))
            {
              is_cavity[id] = true;
              if (cavity_condition >= 0)
                {
                  if (condition_of_boundary[id] >= 0 &&
                      condition_of_boundary[id] != cavity_condition)
                    throw InputError(file,
                                     "Mould/Cavity boundaries",
                                     "cavity boundary '" + name +
                                       "' also has a Boundary condition");
                  condition_of_boundary[id] = cavity_condition;
                }
            }
        }
      for (const auto &c : conditions)
        {
          has_radiation =
            has_radiation ||
            (c.type != BoundaryType::temperature &&
             c.type != BoundaryType::heat_flux &&
             c.type != BoundaryType::adiabatic && c.emissivity > 0.);
          has_dirichlet = has_dirichlet || c.type == BoundaryType::temperature;
        }

      setup_dofs();

      // initial temperature; prescribed temperatures hold from the start
      solution = settings.initial_temperature;
      apply_dirichlet(solution, 0.);
      ghosted = solution;

      build_interface();
      locate_probes();
    }



    template <int dim>
    void
    MouldSolver<dim>::Impl::setup_dofs()
    {
      dof_handler.distribute_dofs(fe);
      owned    = dof_handler.locally_owned_dofs();
      relevant = DoFTools::extract_locally_relevant_dofs(dof_handler);

      hanging.clear();
      hanging.reinit(relevant);
      DoFTools::make_hanging_node_constraints(dof_handler, hanging);
      hanging.close();

      homogeneous.clear();
      homogeneous.reinit(relevant);
      DoFTools::make_hanging_node_constraints(dof_handler, homogeneous);
      dirichlet_dofs.clear();
      for (unsigned int c = 0; c < conditions.size(); ++c)
        if (conditions[c].type == BoundaryType::temperature)
          {
            std::map<types::boundary_id, const Function<dim> *> functions;
            Functions::ZeroFunction<dim>                        zero;
            for (unsigned int id = 0; id < condition_of_boundary.size(); ++id)
              if (condition_of_boundary[id] == static_cast<int>(c))
                functions[id] = &zero;
            std::map<types::global_dof_index, double> values;
            VectorTools::interpolate_boundary_values(mapping,
                                                     dof_handler,
                                                     functions,
                                                     values);
            for (const auto &v : values)
              if (owned.is_element(v.first))
                dirichlet_dofs.emplace_back(v.first, c);
            VectorTools::interpolate_boundary_values(mapping,
                                                     dof_handler,
                                                     functions,
                                                     homogeneous);
          }
      homogeneous.close();

      DynamicSparsityPattern dsp(relevant);
      DoFTools::make_sparsity_pattern(dof_handler, dsp, homogeneous, false);
      SparsityTools::distribute_sparsity_pattern(dsp, owned, comm, relevant);
      matrix.reinit(owned, owned, dsp, comm);
      if (settings.time_scheme == TimeScheme::arkode)
        {
          mass_matrix.reinit(owned, owned, dsp, comm);
          stiffness_matrix.reinit(owned, owned, dsp, comm);
          mass_diagonal.reinit(owned, comm);
          inverse_mass_diagonal.reinit(owned, comm);
        }
      matrix_valid = false;
      amg.reset();

      solution.reinit(owned, comm);
      ghosted.reinit(owned, relevant, comm);
      old_ghosted.reinit(owned, relevant, comm);
    }



    template <int dim>
    void
    MouldSolver<dim>::Impl::build_interface()
    {
      // Each rank lists the face quadrature points of its cavity faces; all
      // ranks then sort the gathered list by position, which gives an order
      // that does not depend on the partition.
      const unsigned int         width = 2 * dim + 3;
      std::vector<double>        local;
      std::vector<std::uint64_t> local_keys;
      FEFaceValues<dim>          fe_face(mapping,
                                fe,
                                face_quadrature,
                                update_quadrature_points |
                                  update_normal_vectors | update_JxW_values);
      const double               rank = Utilities::MPI::this_mpi_process(comm);
      unsigned int               n_local = 0;
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          for (const unsigned int f : cell->face_indices())
            if (cell->face(f)->at_boundary() &&
                is_cavity[cell->face(f)->boundary_id()])
              {
                fe_face.reinit(cell, f);
                local_keys.push_back(cell->active_cell_index() *
                                       GeometryInfo<dim>::faces_per_cell +
                                     f);
                for (unsigned int q = 0; q < face_quadrature.size(); ++q)
                  {
                    for (int d = 0; d < dim; ++d)
                      local.push_back(fe_face.quadrature_point(q)[d]);
                    for (int d = 0; d < dim; ++d)
                      local.push_back(fe_face.normal_vector(q)[d]);
                    local.push_back(fe_face.JxW(q));
                    local.push_back(rank);
                    local.push_back(n_local++);
                  }
              }
      const auto                  all = Utilities::MPI::all_gather(comm, local);
      std::vector<const double *> entries;
      for (const auto &part : all)
        for (std::size_t i = 0; i < part.size(); i += width)
          entries.push_back(part.data() + i);
      std::sort(entries.begin(),
                entries.end(),
                [](const double *a, const double *b) {
                  return std::lexicographical_compare(a, a + dim, b, b + dim);
                });
      if_points.resize(entries.size());
      if_normals.resize(entries.size());
      if_weights.resize(entries.size());
      if_local_global.assign(n_local, 0);
      for (unsigned int g = 0; g < entries.size(); ++g)
        {
          for (int d = 0; d < dim; ++d)
            {
              if_points[g][d]  = entries[g][d];
              if_normals[g][d] = entries[g][dim + d];
            }
          if_weights[g] = entries[g][2 * dim];
          if (entries[g][2 * dim + 1] == rank)
            if_local_global[static_cast<unsigned int>(
              entries[g][2 * dim + 2])] = g;
        }
      if_first.clear();
      for (unsigned int i = 0; i < local_keys.size(); ++i)
        if_first[local_keys[i]] = i * face_quadrature.size();
      pending_heat.clear();
      heat_pending = false;
    }



    template <int dim>
    std::vector<typename MouldSolver<dim>::Impl::ProbeLocation>
    MouldSolver<dim>::Impl::locate(
      const std::vector<dealii::Point<dim>> &points,
      const bool                             allow_outside,
      std::vector<unsigned int>             &outside) const
    {
      std::vector<ProbeLocation> where(points.size());
      const unsigned int         rank = Utilities::MPI::this_mpi_process(comm);
      const unsigned int        n_ranks = Utilities::MPI::n_mpi_processes(comm);
      std::vector<unsigned int> owner(points.size(), n_ranks);
      for (unsigned int i = 0; i < points.size(); ++i)
        try
          {
            const auto found =
              GridTools::find_active_cell_around_point(mapping,
                                                       dof_handler,
                                                       points[i]);
            if (found.first.state() == IteratorState::valid &&
                found.first->is_locally_owned())
              {
                where[i].cell = found.first;
                where[i].reference =
                  GeometryInfo<dim>::project_to_unit_cell(found.second);
                owner[i] = rank;
              }
          }
        catch (...)
          {
            // not in this rank's part of the mesh
          }
      // A point on a face between ranks: the lowest rank takes it.
      Utilities::MPI::min(owner, comm, owner);
      outside.clear();
      for (unsigned int i = 0; i < points.size(); ++i)
        {
          if (owner[i] < n_ranks)
            {
              where[i].local = owner[i] == rank;
              continue;
            }
          outside.push_back(i);
          if (!allow_outside)
            continue;
          // Outside the mesh: the nearest locally owned cell centre, then the
          // closest point of that cell.
          double best = std::numeric_limits<double>::max();
          for (const auto &cell : dof_handler.active_cell_iterators())
            if (cell->is_locally_owned())
              {
                const double d = cell->center().distance(points[i]);
                if (d < best)
                  {
                    best          = d;
                    where[i].cell = cell;
                  }
              }
          const double       global_best = Utilities::MPI::min(best, comm);
          const unsigned int chosen =
            Utilities::MPI::min(best == global_best ? rank : n_ranks, comm);
          where[i].local = chosen == rank;
          if (where[i].local)
            {
              dealii::Point<dim> unit;
              for (int d = 0; d < dim; ++d)
                unit[d] = 0.5;
              try
                {
                  unit = mapping.transform_real_to_unit_cell(where[i].cell,
                                                             points[i]);
                }
              catch (...)
                {
                  // far outside: the cell centre
                }
              where[i].reference =
                GeometryInfo<dim>::project_to_unit_cell(unit);
            }
        }
      for (auto &w : where)
        if (w.local)
          {
            w.dofs.resize(fe.n_dofs_per_cell());
            w.cell->get_dof_indices(w.dofs);
            w.weights.resize(fe.n_dofs_per_cell());
            for (unsigned int j = 0; j < fe.n_dofs_per_cell(); ++j)
              w.weights[j] = fe.shape_value(j, w.reference);
          }
      return where;
    }



    template <int dim>
    std::vector<double>
    MouldSolver<dim>::Impl::evaluate(const std::vector<ProbeLocation> &where,
                                     const bool conductivity) const
    {
      std::vector<double> v(where.size(), 0.);
      // One gather of every DoF the local points need, then each point's
      // weighted sum (the nodal values satisfy the hanging-node
      // constraints, as FEValues::get_function_values would read them).
      std::vector<types::global_dof_index> dofs;
      for (const auto &w : where)
        if (w.local)
          dofs.insert(dofs.end(), w.dofs.begin(), w.dofs.end());
      std::vector<PetscScalar> values(dofs.size());
      if (!dofs.empty())
        ghosted.extract_subvector_to(dofs, values);
      std::size_t offset = 0;
      for (unsigned int i = 0; i < where.size(); ++i)
        if (where[i].local)
          {
            double T = 0.;
            for (std::size_t j = 0; j < where[i].weights.size(); ++j)
              T += where[i].weights[j] * values[offset + j];
            offset += where[i].weights.size();
            v[i] =
              conductivity ?
                settings.materials[material_of_id[where[i].cell->material_id()]]
                  .second.conductivity.value(T) :
                T;
          }
      Utilities::MPI::sum(v, comm, v);
      return v;
    }



    template <int dim>
    void
    MouldSolver<dim>::Impl::locate_probes()
    {
      std::vector<dealii::Point<dim>> points(settings.probes.size());
      for (unsigned int i = 0; i < settings.probes.size(); ++i)
        for (int d = 0; d < dim; ++d)
          points[i][d] = settings.probes[i].second[d];
      std::vector<unsigned int> outside;
      probes = locate(points, false, outside);
      if (!outside.empty())
        {
          const unsigned int i = outside.front();
          std::string        where;
          for (int d = 0; d < dim; ++d)
            where += (d ? ", " : "") + std::to_string(points[i][d]);
          throw InputError(settings.input_file,
                           "Mould/Probes",
                           "probe '" + settings.probes[i].first + "' at (" +
                             where + ") lies outside the mould mesh",
                           "points inside the mould [m]");
        }
      samples = locate(sample_points, true, outside);
    }



    // ------------------------------------------------------------------
    // boundary data

    template <int dim>
    BoundaryState
    MouldSolver<dim>::Impl::boundary_state(const int    c,
                                           const double time,
                                           const double t_mid) const
    {
      BoundaryState s;
      if (c < 0)
        return s;
      const MouldBoundary &b = conditions[c];
      s.type                 = b.type;
      s.emissivity           = b.emissivity;
      if (c == cavity_condition && settings.n_cycles > 0 &&
          !settings.cycle_phases.empty())
        {
          // Die cycling: the phase that holds in the middle of the step, so
          // that a step ending on a phase change belongs to one phase.
          const double period = settings.cycle_period();
          double       local  = std::fmod(std::max(t_mid, 0.), period);
          for (const auto &phase : settings.cycle_phases)
            {
              s.h           = phase.heat_transfer_coefficient;
              s.temperature = phase.temperature;
              if (local < phase.duration)
                break;
              local -= phase.duration;
            }
          s.type       = BoundaryType::convection;
          s.emissivity = 0.;
          return s;
        }
      s.temperature = b.temperature.value(time);
      s.flux        = b.heat_flux.value(time);
      s.h           = b.heat_transfer_coefficient.value(time);
      if (b.type == BoundaryType::radiation)
        s.h = 0.;
      if (b.type == BoundaryType::melt_contact)
        s.emissivity = 0.;
      return s;
    }



    template <int dim>
    bool
    MouldSolver<dim>::Impl::boundaries_time_dependent() const
    {
      for (unsigned int c = 0; c < conditions.size(); ++c)
        {
          const auto &b = conditions[c];
          if (static_cast<int>(c) == cavity_condition && settings.n_cycles > 0)
            return true;
          if (b.type != BoundaryType::radiation &&
              !b.heat_transfer_coefficient.is_constant())
            return true;
        }
      return false;
    }



    template <int dim>
    void
    MouldSolver<dim>::Impl::apply_dirichlet(VectorType  &v,
                                            const double time) const
    {
      for (const auto &d : dirichlet_dofs)
        v[d.first] = conditions[d.second].temperature.value(time);
      v.compress(VectorOperation::insert);
      hanging.distribute(v);
    }



    // ------------------------------------------------------------------
    // assembly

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
    MouldSolver<dim>::Impl::add_boundary_terms(
      const typename DoFHandler<dim>::active_cell_iterator &cell,
      const std::vector<BoundaryState>                     &state_new,
      const VectorType                                     &T_new,
      const double                                          weight_new,
      const std::vector<BoundaryState>                     &state_old,
      const VectorType                                     *T_old,
      const double                                          weight_old,
      const double                                          pending_scale,
      FEFaceValues<dim>                                    &fe_face,
      Vector<double>                                       &cell_rhs,
      FullMatrix<double>                                   *cell_matrix) const
    {
      const unsigned int  n     = cell_rhs.size();
      const bool          older = T_old != nullptr && weight_old != 0.;
      std::vector<double> Tf(face_quadrature.size()),
        Tof(face_quadrature.size());
      double total = 0.;
      for (const unsigned int f : cell->face_indices())
        {
          if (!cell->face(f)->at_boundary())
            continue;
          const unsigned int id = cell->face(f)->boundary_id();
          if (heat_pending && is_cavity[id])
            {
              total +=
                add_pending_heat(cell, f, fe_face, pending_scale, cell_rhs);
              continue;
            }
          const int c = condition_of_boundary[id];
          if (c < 0 || conditions[c].type == BoundaryType::temperature ||
              conditions[c].type == BoundaryType::adiabatic)
            continue;
          fe_face.reinit(cell, f);
          fe_face.get_function_values(T_new, Tf);
          if (older)
            fe_face.get_function_values(*T_old, Tof);
          for (unsigned int q = 0; q < face_quadrature.size(); ++q)
            {
              const double JxW  = fe_face.JxW(q);
              double       heat = weight_new * state_new[c].heat_flux(Tf[q]);
              if (older)
                heat += weight_old * state_old[c].heat_flux(Tof[q]);
              total += heat * JxW;
              const double dq =
                weight_new * state_new[c].heat_flux_derivative(Tf[q]);
              for (unsigned int i = 0; i < n; ++i)
                {
                  const double phi_i = fe_face.shape_value(i, q);
                  cell_rhs(i) += heat * phi_i * JxW;
                  if (cell_matrix)
                    for (unsigned int j = 0; j < n; ++j)
                      (*cell_matrix)(i, j) +=
                        dq * phi_i * fe_face.shape_value(j, q) * JxW;
                }
            }
        }
      return total;
    }



    template <int dim>
    double
    MouldSolver<dim>::Impl::add_pending_heat(
      const typename DoFHandler<dim>::active_cell_iterator &cell,
      const unsigned int                                    f,
      FEFaceValues<dim>                                    &fe_face,
      const double                                          scale,
      Vector<double>                                       &cell_rhs) const
    {
      fe_face.reinit(cell, f);
      const unsigned int first = if_first.at(
        cell->active_cell_index() * GeometryInfo<dim>::faces_per_cell + f);
      double total = 0.;
      for (unsigned int q = 0; q < fe_face.n_quadrature_points; ++q)
        {
          const double Q = pending_heat[if_local_global[first + q]] * scale;
          total += Q;
          for (unsigned int i = 0; i < cell_rhs.size(); ++i)
            cell_rhs(i) += Q * fe_face.shape_value(i, q);
        }
      return total;
    }



    template <int dim>
    unsigned int
    MouldSolver<dim>::Impl::solve(const MatrixType &A,
                                  VectorType       &x,
                                  const VectorType &b,
                                  const bool        rebuild_amg)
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
      SolverControl        control(5000, settings.linear_tolerance * norm);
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



    // ------------------------------------------------------------------
    // time stepping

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
      // imposes the prescribed temperatures and hanging-node values first.
      auto ghosted_state = [this](const double time, const VectorType &y) {
        VectorType full(y);
        apply_dirichlet(full, time);
        VectorType g(owned, relevant, comm);
        g = full;
        return g;
      };
      arkode->implicit_function = [this, ghosted_state](const double      time,
                                                        const VectorType &y,
                                                        VectorType       &f) {
        const VectorType g = ghosted_state(time, y);
        assemble_ode(&g, time, &f, nullptr, nullptr);
        return 0;
      };
      const bool lumped        = settings.mass_matrix == MassMatrix::lumped;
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
      arkode->jacobian_times_setup = [this, ghosted_state](const double time,
                                                           const VectorType &y,
                                                           const VectorType &) {
        const VectorType g = ghosted_state(time, y);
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
      arkode->jacobian_preconditioner_setup =
        [this, ghosted_state](const double      time,
                              const VectorType &y,
                              const VectorType &,
                              const int,
                              int         &jcur,
                              const double gamma) {
          const VectorType g = ghosted_state(time, y);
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
    MouldSolver<dim>::Impl::refine()
    {
      Vector<float> estimated(tria.n_active_cells());
      KellyErrorEstimator<dim>::estimate(
        mapping, dof_handler, face_quadrature, {}, ghosted, estimated);
      parallel::distributed::GridRefinement::refine_and_coarsen_fixed_number(
        tria,
        estimated,
        settings.refine_fraction,
        settings.coarsen_fraction,
        settings.max_cells);
      // Stay between the initial mesh and Max level above it.
      for (const auto &cell : tria.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            if (cell->level() >=
                static_cast<int>(settings.global_refinements +
                                 settings.max_refinement_level))
              cell->clear_refine_flag();
            if (cell->level() <= static_cast<int>(settings.global_refinements))
              cell->clear_coarsen_flag();
          }
      const double energy_before = stored_energy(ghosted);
      parallel::distributed::SolutionTransfer<dim, VectorType> transfer(
        dof_handler);
      tria.prepare_coarsening_and_refinement();
      transfer.prepare_for_coarsening_and_refinement(ghosted);
      tria.execute_coarsening_and_refinement();
      setup_dofs();
      transfer.interpolate(solution);
      hanging.distribute(solution);
      ghosted = solution;
      remap_energy += stored_energy(ghosted) - energy_before;
      build_interface();
      locate_probes();
      arkode.reset();
      arkode_started = false;
    }



    // ------------------------------------------------------------------
    // the facade

    template <int dim>
    MouldSolver<dim>::MouldSolver(const MouldSettings &settings, MPI_Comm comm)
      : impl(std::make_unique<Impl>(settings, comm))
    {}



    template <int dim>
    MouldSolver<dim>::~MouldSolver() = default;



    template <int dim>
    void
    MouldSolver<dim>::advance(const double dt)
    {
      AssertThrow(dt > 0., ExcMessage("MouldSolver::advance needs dt > 0"));
      Impl &s = *impl;
      if (s.settings.time_scheme == TimeScheme::arkode)
        s.advance_arkode(dt);
      else
        s.advance_theta(dt);
      s.t += dt;
      ++s.n_steps;
      s.heat_pending = false;
      if (s.settings.adaptive_refinement &&
          s.n_steps % s.settings.refinement_interval == 0)
        s.refine();
    }



    template <int dim>
    double
    MouldSolver<dim>::time() const
    {
      return impl->t;
    }



    template <int dim>
    unsigned long
    MouldSolver<dim>::n_dofs() const
    {
      return impl->dof_handler.n_dofs();
    }



    template <int dim>
    unsigned long
    MouldSolver<dim>::n_cells() const
    {
      return impl->tria.n_global_active_cells();
    }



    template <int dim>
    double
    MouldSolver<dim>::stored_energy() const
    {
      return impl->stored_energy(impl->ghosted);
    }



    template <int dim>
    double
    MouldSolver<dim>::last_stored_energy_change() const
    {
      return impl->step_energy;
    }



    template <int dim>
    double
    MouldSolver<dim>::boundary_heat_inflow() const
    {
      return impl->inflow;
    }



    template <int dim>
    double
    MouldSolver<dim>::source_heat() const
    {
      return impl->source_total;
    }



    template <int dim>
    double
    MouldSolver<dim>::refinement_energy_change() const
    {
      return impl->remap_energy;
    }



    template <int dim>
    unsigned int
    MouldSolver<dim>::last_linear_iterations() const
    {
      return impl->last_cg;
    }



    template <int dim>
    unsigned int
    MouldSolver<dim>::last_nonlinear_iterations() const
    {
      return impl->last_nonlinear;
    }



    template <int dim>
    const std::vector<std::array<double, dim>> &
    MouldSolver<dim>::interface_points() const
    {
      return impl->if_points;
    }



    template <int dim>
    const std::vector<std::array<double, dim>> &
    MouldSolver<dim>::interface_normals() const
    {
      return impl->if_normals;
    }



    template <int dim>
    const std::vector<double> &
    MouldSolver<dim>::interface_weights() const
    {
      return impl->if_weights;
    }



    template <int dim>
    std::vector<double>
    MouldSolver<dim>::interface_temperatures() const
    {
      const Impl         &s = *impl;
      std::vector<double> T(s.if_points.size(), 0.);
      FEFaceValues<dim>   fe_face(s.mapping,
                                s.fe,
                                s.face_quadrature,
                                update_values);
      std::vector<double> Tf(s.face_quadrature.size());
      for (const auto &cell : s.dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          for (const unsigned int f : cell->face_indices())
            if (cell->face(f)->at_boundary() &&
                s.is_cavity[cell->face(f)->boundary_id()])
              {
                fe_face.reinit(cell, f);
                fe_face.get_function_values(s.ghosted, Tf);
                const unsigned int first =
                  s.if_first.at(cell->active_cell_index() *
                                  GeometryInfo<dim>::faces_per_cell +
                                f);
                for (unsigned int q = 0; q < Tf.size(); ++q)
                  T[s.if_local_global[first + q]] = Tf[q];
              }
      Utilities::MPI::sum(T, s.comm, T);
      return T;
    }



    template <int dim>
    void
    MouldSolver<dim>::set_interface_heat(const std::vector<double> &heat_joules)
    {
      AssertThrow(
        heat_joules.size() == impl->if_points.size(),
        ExcMessage("set_interface_heat: " + std::to_string(heat_joules.size()) +
                   " values for " + std::to_string(impl->if_points.size()) +
                   " interface points"));
      impl->pending_heat = heat_joules;
      impl->heat_pending = true;
    }



    template <int dim>
    std::vector<double>
    MouldSolver<dim>::probe_temperatures() const
    {
      return impl->evaluate(impl->probes, false);
    }



    template <int dim>
    std::vector<unsigned int>
    MouldSolver<dim>::set_sample_points(const std::vector<Point> &points)
    {
      impl->sample_points.resize(points.size());
      for (unsigned int i = 0; i < points.size(); ++i)
        for (int d = 0; d < dim; ++d)
          impl->sample_points[i][d] = points[i][d];
      std::vector<unsigned int> outside;
      impl->samples = impl->locate(impl->sample_points, true, outside);
      return outside;
    }



    template <int dim>
    std::vector<double>
    MouldSolver<dim>::sample_temperatures() const
    {
      return impl->evaluate(impl->samples, false);
    }



    template <int dim>
    std::vector<double>
    MouldSolver<dim>::sample_conductivities() const
    {
      return impl->evaluate(impl->samples, true);
    }



    template <int dim>
    std::vector<std::string>
    MouldSolver<dim>::probe_names() const
    {
      std::vector<std::string> names;
      for (const auto &p : impl->settings.probes)
        names.push_back(p.first);
      return names;
    }



    template <int dim>
    std::string
    MouldSolver<dim>::write_output(const std::string &directory,
                                   const unsigned int index) const
    {
      const Impl &s = *impl;
      VectorType  celsius_owned(s.owned, s.comm);
      celsius_owned = s.solution;
      celsius_owned.add(-273.15);
      VectorType celsius(s.owned, s.relevant, s.comm);
      celsius = celsius_owned;

      Vector<float> material(s.tria.n_active_cells()),
        partition(s.tria.n_active_cells());
      for (const auto &cell : s.tria.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            material(cell->active_cell_index()) = cell->material_id();
            partition(cell->active_cell_index()) =
              s.tria.locally_owned_subdomain();
          }
      DataOut<dim> data_out;
      data_out.attach_dof_handler(s.dof_handler);
      data_out.add_data_vector(s.ghosted, "temperature_K");
      data_out.add_data_vector(celsius, "temperature_C");
      data_out.add_data_vector(material, "material_id");
      data_out.add_data_vector(partition, "partition");
      data_out.build_patches(s.mapping, s.fe.degree);
      DataOutBase::VtkFlags flags;
      flags.time = s.t;
      data_out.set_flags(flags);

      const unsigned int rank    = Utilities::MPI::this_mpi_process(s.comm);
      const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(s.comm);
      const std::string  base = "mould_" + Utilities::int_to_string(index, 5);
      const std::string  prefix =
        directory.empty() ? std::string() : directory + "/";
      if (n_ranks == 1)
        {
          const std::string name = base + ".vtu";
          write_file_atomically(prefix + name, [&](std::ostream &out) {
            data_out.write_vtu(out);
          });
          return name;
        }
      const std::string piece =
        base + "." + Utilities::int_to_string(rank, 4) + ".vtu";
      write_file_atomically(prefix + piece, [&](std::ostream &out) {
        data_out.write_vtu(out);
      });
      MPI_Barrier(s.comm);
      const std::string record = base + ".pvtu";
      if (rank == 0)
        {
          std::vector<std::string> pieces;
          for (unsigned int r = 0; r < n_ranks; ++r)
            pieces.push_back(base + "." + Utilities::int_to_string(r, 4) +
                             ".vtu");
          write_file_atomically(prefix + record, [&](std::ostream &out) {
            data_out.write_pvtu_record(out, pieces);
          });
        }
      MPI_Barrier(s.comm);
      return record;
    }



    template <int dim>
    void
    MouldSolver<dim>::set_temperature(
      const std::function<double(const Point &)> &T)
    {
      Impl &s = *impl;
      class Wrapped : public Function<dim>
      {
      public:
        Wrapped(const std::function<double(const Point &)> &f)
          : f(f)
        {}
        double
        value(const dealii::Point<dim> &p, const unsigned int) const override
        {
          Point x;
          for (int d = 0; d < dim; ++d)
            x[d] = p[d];
          return f(x);
        }
        const std::function<double(const Point &)> &f;
      };
      VectorTools::interpolate(s.mapping,
                               s.dof_handler,
                               Wrapped(T),
                               s.solution);
      s.apply_dirichlet(s.solution, s.t);
      s.ghosted        = s.solution;
      s.arkode_started = false;
      s.arkode.reset();
    }



    template <int dim>
    void
    MouldSolver<dim>::set_heat_source(
      const std::function<double(const Point &, double)> &q)
    {
      impl->source = [q](const dealii::Point<dim> &p, const double time) {
        Point x;
        for (int d = 0; d < dim; ++d)
          x[d] = p[d];
        return q(x, time);
      };
      impl->matrix_valid = false;
      impl->arkode.reset();
    }



    template <int dim>
    double
    MouldSolver<dim>::l2_error(
      const std::function<double(const Point &)> &exact) const
    {
      const Impl         &s = *impl;
      const QGauss<dim>   quadrature(s.fe.degree + 2);
      FEValues<dim>       fe_values(s.mapping,
                              s.fe,
                              quadrature,
                              update_values | update_quadrature_points |
                                update_JxW_values);
      std::vector<double> Tq(quadrature.size());
      double              e2 = 0.;
      for (const auto &cell : s.dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fe_values.reinit(cell);
            fe_values.get_function_values(s.ghosted, Tq);
            for (unsigned int q = 0; q < quadrature.size(); ++q)
              {
                Point x;
                for (int d = 0; d < dim; ++d)
                  x[d] = fe_values.quadrature_point(q)[d];
                const double diff = Tq[q] - exact(x);
                e2 += diff * diff * fe_values.JxW(q);
              }
          }
      return std::sqrt(Utilities::MPI::sum(e2, s.comm));
    }

    // ------------------------------------------------------------------
    // checkpoint and restart

    template <int dim>
    void
    MouldSolver<dim>::save_state(StateArchive &archive) const
    {
      const Impl &s = *impl;
      AssertThrow(!s.settings.adaptive_refinement,
                  ExcMessage("MouldSolver::save_state needs a fixed mesh; "
                             "adaptive refinement changes it and the "
                             "archive holds no mesh"));
      // Owned values with their global indices, gathered: the archive is
      // the same on every rank and independent of how the run was split.
      std::vector<types::global_dof_index> index;
      std::vector<double>                  value;
      for (const auto i : s.owned)
        {
          index.push_back(i);
          value.push_back(s.solution[i]);
        }
      const auto          all_index = Utilities::MPI::all_gather(s.comm, index);
      const auto          all_value = Utilities::MPI::all_gather(s.comm, value);
      std::vector<double> T(s.dof_handler.n_dofs(), 0.);
      for (std::size_t r = 0; r < all_index.size(); ++r)
        for (std::size_t k = 0; k < all_index[r].size(); ++k)
          T[all_index[r][k]] = all_value[r][k];
      archive.put_reals("fem/temperature", std::move(T));
      archive.put_integers(
        "fem/layout",
        {static_cast<std::int64_t>(s.dof_handler.n_dofs()),
         static_cast<std::int64_t>(s.tria.n_global_active_cells()),
         static_cast<std::int64_t>(Utilities::MPI::n_mpi_processes(s.comm)),
         static_cast<std::int64_t>(s.settings.fe_degree)});
      archive.put_real("fem/time", s.t);
      archive.put_integer("fem/steps", static_cast<std::int64_t>(s.n_steps));
      // Die cycling is a function of the clock (phase = t mod period); kept
      // for the reader of the file.
      const bool cycling =
        s.settings.n_cycles > 0 && !s.settings.cycle_phases.empty();
      archive.put_real("fem/cycle_phase_time",
                       cycling ? std::fmod(std::max(s.t, 0.),
                                           s.settings.cycle_period()) :
                                 0.);
      archive.put_reals("fem/heat_totals",
                        {s.inflow, s.source_total, s.remap_energy});
      archive.put_integers("fem/last_iterations",
                           {s.last_cg, s.last_nonlinear});
      archive.put_reals("fem/pending_heat", s.pending_heat);
      archive.put_integer("fem/heat_pending", s.heat_pending ? 1 : 0);
    }



    template <int dim>
    void
    MouldSolver<dim>::load_state(const StateArchive &archive)
    {
      Impl &s = *impl;
      AssertThrow(!s.settings.adaptive_refinement,
                  ExcMessage("MouldSolver::load_state needs a fixed mesh"));
      const auto &layout = archive.integers("fem/layout");
      if (layout.size() != 4 ||
          layout[0] != static_cast<std::int64_t>(s.dof_handler.n_dofs()) ||
          layout[1] !=
            static_cast<std::int64_t>(s.tria.n_global_active_cells()) ||
          layout[3] != static_cast<std::int64_t>(s.settings.fe_degree))
        throw std::runtime_error("the saved mould state is of another mesh");
      // The global numbering of a distributed mesh depends on the
      // partition.
      if (layout[2] !=
          static_cast<std::int64_t>(Utilities::MPI::n_mpi_processes(s.comm)))
        throw std::runtime_error("the saved mould state was written by " +
                                 std::to_string(layout[2]) +
                                 " MPI ranks; restart it on as many");
      const std::vector<double> &T = archive.reals("fem/temperature");
      if (T.size() != s.dof_handler.n_dofs())
        throw std::runtime_error(
          "the saved mould temperature has " + std::to_string(T.size()) +
          " values for " + std::to_string(s.dof_handler.n_dofs()) + " DoFs");
      for (const auto i : s.owned)
        s.solution[i] = T[i];
      s.solution.compress(VectorOperation::insert);
      s.ghosted = s.solution;
      s.t       = archive.real("fem/time");
      s.n_steps = static_cast<unsigned long>(archive.integer("fem/steps"));
      const auto &totals = archive.reals("fem/heat_totals");
      s.inflow           = totals.at(0);
      s.source_total     = totals.at(1);
      s.remap_energy     = totals.at(2);
      const auto &its    = archive.integers("fem/last_iterations");
      s.last_cg          = static_cast<unsigned int>(its.at(0));
      s.last_nonlinear   = static_cast<unsigned int>(its.at(1));
      s.pending_heat     = archive.reals("fem/pending_heat");
      s.heat_pending     = archive.integer("fem/heat_pending") != 0;
      // The cached matrix and preconditioner are rebuilt from the restored
      // data: the same bits as the saving run's, without trusting a cache
      // that another state left.
      s.matrix_valid     = false;
      s.arkode_started   = false;
      s.heat_was_pending = false;
      s.arkode.reset();
    }



    template class MouldSolver<2>;
    template class MouldSolver<3>;
  } // namespace fem
} // namespace sphcast
