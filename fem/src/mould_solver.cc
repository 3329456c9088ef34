// The mould heat-conduction solver's facade: distributed Lagrange finite
// elements, theta scheme on the specific energy or SUNDIALS ARKODE, PETSc
// CG with BoomerAMG. This file holds the public members (the coupling
// interface, probes, output, checkpoints); the solver's pieces are in
// mould_solver_{setup,boundaries,assembly,time_stepping}.cc, its state in
// mould_solver_impl.h.
#include "mould_solver_impl.h"

#include <cmath>
#include <deal.II/base/function.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/vector_tools.h>
#include <sphcast/common/atomic_file.h>
#include <sphcast/common/units.h>
#include <stdexcept>

namespace sphcast
{
  namespace fem
  {
    using namespace dealii;
    using internal::VectorType;



    // ------------------------------------------------------------------
    // life cycle and time stepping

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



    // ------------------------------------------------------------------
    // clock, sizes and the energy ledger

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



    // ------------------------------------------------------------------
    // coupling interface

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



    // ------------------------------------------------------------------
    // probes and coupling samples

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
    std::vector<double>
    MouldSolver<dim>::sample_response(const std::vector<double> &heat_joules,
                                      const double relative_tolerance)
    {
      AssertThrow(heat_joules.size() == impl->if_points.size(),
                  ExcMessage(
                    "sample_response: " + std::to_string(heat_joules.size()) +
                    " values for " + std::to_string(impl->if_points.size()) +
                    " interface points"));
      return impl->response_at_samples(heat_joules, relative_tolerance);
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



    // ------------------------------------------------------------------
    // output

    template <int dim>
    std::string
    MouldSolver<dim>::write_output(const std::string &directory,
                                   const unsigned int index) const
    {
      const Impl &s = *impl;
      VectorType  celsius_owned(s.owned, s.comm);
      celsius_owned = s.solution;
      celsius_owned.add(-zero_celsius_in_kelvin);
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



    // ------------------------------------------------------------------
    // verification hooks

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
