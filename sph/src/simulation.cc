/**
 * @file
 * Simulation<dim>, the weakly compressible SPH flow solver of the melt: its
 * public interface and the step that drives the physics held in the files
 * beside it (particle_generation.cc, flow_continuity.cc, flow_momentum.cc,
 * boundary_extrapolation.cc, inflow_outflow.cc, pistons.cc,
 * time_integration.cc, density_reinitialisation.cc, diagnostics.cc,
 * simulation_state.cc).
 */

#include "simulation_implementation.h"

#include <sphcast/common/section_timer.h>

namespace sphcast
{
  namespace sph
  {
    using namespace internal;

    // ---------------------------------------------------------------- public

    template <int dim>
    Simulation<dim>::Simulation(const SceneSettings &settings)
      : impl(std::make_unique<Implementation>(settings))
    {}

    template <int dim>
    Simulation<dim>::~Simulation() = default;

    template <int dim>
    void
    Simulation<dim>::add_module(std::shared_ptr<PhysicsModule<dim>> module)
    {
      Implementation &I = *impl;
      if (!I.cells_valid)
        I.build_cells();
      I.modules.push_back(module);
      StepContext<dim> ctx = I.context();
      module->initialise(ctx);
      // The accelerations the first kick uses include the module's force.
      if (I.flow_active())
        module->add_accelerations(ctx);
    }

    template <int dim>
    double
    Simulation<dim>::step()
    {
      // Phases of the profile (SectionTimer: one clock read per boundary).
      static const unsigned int t_search =
                                  SectionTimer::section("sph_neighbour_search"),
                                t_forces = SectionTimer::section("sph_forces"),
                                t_integrate =
                                  SectionTimer::section("sph_integration");
      SectionTimer::Scope timer(t_integrate);
      Implementation     &I  = *impl;
      const double        dt = I.stable_time_step();
      I.last_dt              = dt;
      const bool flow        = I.flow_active();

      if (flow)
        {
          I.kick_and_drift(dt);
          I.move_pistons(dt);
          I.wrap_periodic();
          I.inflow_outflow(dt);
          I.cells_valid = false;
        }
      else if (I.s.flow_enabled)
        I.bring_to_rest();

      timer.switch_to(t_search);
      if (!I.cells_valid)
        {
          if (I.s.reorder_interval > 0 && I.steps % I.s.reorder_interval == 0)
            {
              I.build_cells();
              const std::vector<std::uint32_t> order = I.cells.sorted_indices();
              I.renumber(order);
            }
          I.build_cells();
        }

      StepContext<dim> ctx = I.context();
      timer.switch_to(t_forces);
      if (flow)
        {
          I.update_density(dt);
          I.evaluate_accelerations();
          for (auto &mod : I.modules)
            mod->add_accelerations(ctx);
          I.final_kick(dt);
        }
      // Each module is its own section ("module:" + name), the melt-mould
      // exchange apart from the heat conduction.
      for (auto &mod : I.modules)
        {
          timer.switch_to(SectionTimer::section("module:" + mod->name()));
          mod->compute_rates(ctx);
        }
      for (auto &mod : I.modules)
        {
          timer.switch_to(SectionTimer::section("module:" + mod->name()));
          mod->integrate(ctx);
        }
      timer.switch_to(t_integrate);

      I.time += dt;
      ++I.steps;
      if (I.s.leak_check_interval > 0 && I.steps % I.s.leak_check_interval == 0)
        I.check_leaks();
      if (!I.s.probes.empty())
        I.update_probes();
      if (I.surface_history && flow)
        {
          I.motion_since_surface_sample += I.last_max_speed * dt;
          if (I.motion_since_surface_sample >= 0.5 * I.dp ||
              std::isnan(I.surface_history->last_sample_time()))
            {
              static const unsigned int t_surface =
                SectionTimer::section("sph_fill_indicators");
              timer.switch_to(t_surface);
              I.sample_free_surface();
              timer.switch_to(t_integrate);
            }
        }
      return dt;
    }

    template <int dim>
    double
    Simulation<dim>::time() const
    {
      return impl->time;
    }

    template <int dim>
    unsigned long
    Simulation<dim>::n_steps() const
    {
      return impl->steps;
    }

    template <int dim>
    const Particles<dim> &
    Simulation<dim>::particles() const
    {
      return impl->p;
    }

    template <int dim>
    Particles<dim> &
    Simulation<dim>::particles()
    {
      return impl->p;
    }

    template <int dim>
    std::size_t
    Simulation<dim>::n_fluid_particles() const
    {
      return static_cast<std::size_t>(std::count(impl->p.kind.begin(),
                                                 impl->p.kind.end(),
                                                 ParticleKind::fluid));
    }

    template <int dim>
    std::vector<std::string>
    Simulation<dim>::physics() const
    {
      const SceneSettings     &s = impl->s;
      std::vector<std::string> names;
      if (s.flow_enabled)
        {
          names.push_back("continuity");
          names.push_back("momentum");
          names.push_back("equation_of_state_tait");
          if (s.viscosity == ViscosityModel::cleary1998)
            names.push_back("viscosity_cleary1998");
          else if (s.viscosity == ViscosityModel::morris1997)
            names.push_back("viscosity_morris1997");
          names.push_back(s.boundary == BoundaryModel::adami2012 ?
                            "boundary_adami2012" :
                            "boundary_monaghan1994");
          if (s.boundary == BoundaryModel::adami2012 &&
              s.wall_impact_pressure == WallImpactPressure::zhang2017)
            names.push_back("wall_riemann_pressure_zhang2017");
          if (s.boundary == BoundaryModel::adami2012 &&
              s.wall_contact_force == WallContactForce::monaghan1994)
            names.push_back("wall_contact_monaghan1994");
          if (s.density_diffusion == DensityDiffusion::molteni2009)
            names.push_back("delta_sph_molteni2009");
          else if (s.density_diffusion == DensityDiffusion::fourtakas2019)
            names.push_back("delta_sph_fourtakas2019");
          if (norm(impl->g) > 0.)
            names.push_back("gravity");
          if (s.shepard_interval > 0)
            names.push_back("shepard_reinitialisation");
          if (s.interior_summation_interval > 0)
            names.push_back("interior_summation_density");
          if (s.variable_smoothing_length)
            names.push_back("variable_smoothing_length");
          if (!s.inlets.empty())
            names.push_back("inflow");
          if (!s.outlets.empty())
            names.push_back("outflow");
          if (!s.pistons.empty())
            names.push_back("piston");
        }
      names.push_back("neighbour_search");
      for (const auto &m : impl->modules)
        names.push_back(m->name());
      return names;
    }

    template <int dim>
    std::vector<std::string>
    Simulation<dim>::probe_names() const
    {
      std::vector<std::string> names;
      for (const auto &pr : impl->s.probes)
        names.push_back(pr.name);
      return names;
    }

    template <int dim>
    std::vector<double>
    Simulation<dim>::probe_arrival_times() const
    {
      return impl->arrival;
    }

    template <int dim>
    bool
    Simulation<dim>::has_probes() const
    {
      return !impl->probe_set->empty();
    }

    template <int dim>
    std::vector<std::string>
    Simulation<dim>::probe_columns() const
    {
      return impl->probe_set->column_names();
    }

    template <int dim>
    std::vector<double>
    Simulation<dim>::probe_values() const
    {
      return impl->probe_set->evaluate(impl->p, impl->cells);
    }

    template <int dim>
    double
    Simulation<dim>::smoothing_length() const
    {
      return impl->h;
    }

    template <int dim>
    const std::vector<double> &
    Simulation<dim>::smoothing_lengths() const
    {
      return impl->h_of;
    }

    template <int dim>
    double
    Simulation<dim>::particle_spacing() const
    {
      return impl->dp;
    }

    template <int dim>
    std::pair<Vec<dim>, Vec<dim>>
    Simulation<dim>::domain() const
    {
      return {impl->domain_lo, impl->domain_hi};
    }

    template <int dim>
    double
    Simulation<dim>::sound_speed() const
    {
      return impl->c0;
    }

    template <int dim>
    double
    Simulation<dim>::cleary_xi() const
    {
      return impl->xi;
    }

    template <int dim>
    const CellList<dim> &
    Simulation<dim>::cell_list() const
    {
      return impl->cells;
    }

    template <int dim>
    double
    Simulation<dim>::bytes_per_particle() const
    {
      const Implementation &I = *impl;
      const std::size_t     n = std::max<std::size_t>(I.p.n_particles(), 1);
      const std::size_t     bytes =
        I.p.memory_consumption() + I.cells.memory_consumption() +
        I.wall_viscous_velocity.capacity() * sizeof(Vec<dim>) +
        I.piston_of.capacity() + I.inlet_of.capacity() +
        (I.inverse_density.capacity() + I.pressure_over_density2.capacity() +
         I.thread_density_rates.capacity()) *
          sizeof(double) +
        I.thread_accelerations.capacity() * sizeof(Vec<dim>);
      return static_cast<double>(bytes) / n;
    }

    template <int dim>
    std::size_t
    Simulation<dim>::n_interactions() const
    {
      return impl->interactions;
    }

    template <int dim>
    const SceneSettings &
    Simulation<dim>::settings() const
    {
      return impl->s;
    }

    template class Simulation<2>;
    template class Simulation<3>;
  } // namespace sph
} // namespace sphcast
