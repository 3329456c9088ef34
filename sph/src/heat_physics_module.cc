#include <algorithm>
#include <sphcast/sph/heat/heat_physics_module.h>
#include <sphcast/sph/scene_settings.h>
#include <stdexcept>

namespace sphcast
{
  namespace sph
  {
    template <int dim>
    HeatPhysicsModule<dim>::HeatPhysicsModule(const HeatSettings &settings)
      : heat_settings(settings)
    {}



    template <int dim>
    std::string
    HeatPhysicsModule<dim>::name() const
    {
      return "heat_conduction_cleary1999";
    }



    template <int dim>
    void
    HeatPhysicsModule<dim>::initialise(StepContext<dim> &ctx)
    {
      const ThermalKernel kernel =
        ctx.settings.kernel == KernelType::wendland_c2 ?
          ThermalKernel::wendland_c2_1995 :
          ThermalKernel::cubic_spline_monaghan1992;
      thermal =
        std::make_unique<ThermalSolver<dim>>(heat_settings, ctx.h, kernel);
      thermal->set_n_threads(ctx.settings.n_threads);
      scene_flows = ctx.settings.flow_enabled;
      thermal->initialise(ctx.particles);
      cache_energy(ctx.particles);
      update_viscosity(ctx.particles);
    }



    template <int dim>
    double
    HeatPhysicsModule<dim>::max_time_step(const StepContext<dim> &ctx) const
    {
      if (implicit_at(ctx))
        return std::min(thermal->implicit_time_step(ctx.particles), step_limit);
      return thermal->time_step_limit(ctx.particles);
    }

    template <int dim>
    bool
    HeatPhysicsModule<dim>::implicit_at(const StepContext<dim> &ctx) const
    {
      return !ctx.settings.flow_active_at(ctx.time) && implicit_at_rest();
    }



    template <int dim>
    void
    HeatPhysicsModule<dim>::compute_rates(StepContext<dim> &ctx)
    {
      // First: the implicit step's heat terms ask for it.
      holding = may_hold(ctx);
      if (implicit_at(ctx))
        {
          // The step's end state first, with the other modules' heat
          // terms; then the rates there, which those modules add to again
          // in their own compute_rates().
          typename ThermalSolver<dim>::ImplicitTerms extra;
          if (!implicit_terms.empty())
            extra = [&](Particles<dim> &, std::vector<double> &diagonal) {
              for (ImplicitHeatTerm<dim> *term : implicit_terms)
                term->add_implicit_heat(ctx, diagonal);
            };
          thermal->solve_implicit(ctx.particles,
                                  ctx.cells,
                                  ctx.time_step,
                                  extra);
        }
      if (holding)
        {
          ++n_held;
          return;
        }
      thermal->compute_rates(ctx.particles, ctx.cells);
      evaluated_at = ctx.time;
      // The explicit limit at the evaluation bounds the hold (one pass over
      // the particles' properties per evaluation, not per held step).
      hold_limit  = thermal->time_step_limit(ctx.particles);
      rates_valid = true;
      ++n_evaluated;
    }



    // While the melt flows the step is acoustic, some hundred times below
    // the explicit heat limit: evaluating conduction every step is most of
    // the heat's cost and buys nothing. The rates of an evaluation are held
    // (one explicit Euler step, integrated over the flow steps it spans)
    // while the fastest melt particle moves less than a share of h, so
    // that the pair geometry they were taken at still holds, and no longer
    // than the explicit limit, which keeps the step stable. Pairs are
    // antisymmetric whatever their age: the ledger still closes.
    template <int dim>
    bool
    HeatPhysicsModule<dim>::may_hold(const StepContext<dim> &ctx) const
    {
      const double share = heat_settings.evaluation_displacement;
      if (!(share > 0.) || !rates_valid ||
          !ctx.settings.flow_active_at(ctx.time) || implicit_at(ctx))
        return false;
      const Particles<dim> &p     = ctx.particles;
      double                v2max = 0.;
      const std::ptrdiff_t  n     = p.n_particles();
      const int             team  = thermal->team_size(n);
#pragma omp parallel for num_threads(team) if (team > 1) schedule(static) \
  reduction(max                                                           \
            : v2max)
      for (std::ptrdiff_t i = 0; i < n; ++i)
        if (p.kind[i] == ParticleKind::fluid ||
            p.kind[i] == ParticleKind::inlet)
          v2max = std::max(v2max, norm_square(p.velocity[i]));
      const double held      = ctx.time + ctx.time_step - evaluated_at;
      const double by_motion = v2max > 0. ?
                                 share * ctx.h / std::sqrt(v2max) :
                                 std::numeric_limits<double>::infinity();
      return held <= std::min(by_motion, hold_limit);
    }



    template <int dim>
    void
    HeatPhysicsModule<dim>::integrate(StepContext<dim> &ctx)
    {
      thermal->integrate(ctx.particles, ctx.time_step);
      cache_energy(ctx.particles);
      update_viscosity(ctx.particles);
    }



    template <int dim>
    void
    HeatPhysicsModule<dim>::update_viscosity(Particles<dim> &particles) const
    {
      // The flow's viscous term reads Particles::viscosity (present with
      // solidification): mu(T) raised by the mushy model, so that a
      // particle in the mushy zone resists shear before it freezes.
      if (particles.viscosity.empty())
        return;
      // In parallel: a serial pass over all particles every step is a share
      // of the step that a second thread cannot take.
      const std::ptrdiff_t n    = particles.n_particles();
      const int            team = thermal->team_size(n);
#pragma omp parallel for num_threads(team) if (team > 1) schedule(static)
      for (std::ptrdiff_t i = 0; i < n; ++i)
        if (particles.kind[i] == ParticleKind::fluid ||
            particles.kind[i] == ParticleKind::inlet)
          particles.viscosity[i] = thermal->viscosity(particles, i);
    }



    template <int dim>
    void
    HeatPhysicsModule<dim>::renumbered(
      const std::vector<std::uint32_t> &old_index_of_new)
    {
      // The thermal solver's held arrays are in the old order.
      rates_valid = false;
      // Whatever is not kept was removed: its energy leaves the ledger.
      double total = 0., kept = 0.;
      for (const double e : energy_by_index)
        total += e;
      std::vector<double> renumbered_energy(old_index_of_new.size(), 0.);
      for (std::size_t k = 0; k < old_index_of_new.size(); ++k)
        {
          renumbered_energy[k] = energy_by_index[old_index_of_new[k]];
          kept += renumbered_energy[k];
        }
      energy_by_index.swap(renumbered_energy);
      if (total != kept)
        thermal->account_removed_energy(total - kept);
    }



    template <int dim>
    void
    HeatPhysicsModule<dim>::added(StepContext<dim> &ctx,
                                  const std::size_t begin,
                                  const std::size_t end)
    {
      thermal->initialise_added_particles(ctx.particles,
                                          begin,
                                          end,
                                          heat_settings.initial_temperature);
      rates_valid = false;
      cache_energy(ctx.particles);
      update_viscosity(ctx.particles);
    }



    template <int dim>
    void
    HeatPhysicsModule<dim>::cache_energy(const Particles<dim> &particles)
    {
      const std::ptrdiff_t n = particles.n_particles();
      energy_by_index.resize(n);
      const int team = thermal->team_size(n);
#pragma omp parallel for num_threads(team) if (team > 1) schedule(static)
      for (std::ptrdiff_t i = 0; i < n; ++i)
        energy_by_index[i] =
          thermal->role(particles, i) == ThermalRole::active ?
            particles.mass[i] * particles.enthalpy[i] :
            0.;
    }



    template <int dim>
    void
    HeatPhysicsModule<dim>::save_state(StateArchive      &archive,
                                       const std::string &prefix) const
    {
      thermal->save_state(archive, prefix + "thermal_solver/");
      // As the saving run held it (an outlet books the removed particles'
      // energy from this cache), rather than recomputed.
      archive.put_reals(prefix + "energy_by_index", energy_by_index);
      archive.put_reals(prefix + "rate_hold",
                        {evaluated_at, rates_valid ? 1. : 0., hold_limit});
    }



    template <int dim>
    void
    HeatPhysicsModule<dim>::load_state(const StateArchive &archive,
                                       const std::string  &prefix)
    {
      thermal->load_state(archive, prefix + "thermal_solver/");
      energy_by_index = archive.reals(prefix + "energy_by_index");
      // A checkpoint from before the hold existed evaluates at once.
      rates_valid = false;
      if (archive.contains(prefix + "rate_hold"))
        {
          const auto &hold = archive.reals(prefix + "rate_hold");
          evaluated_at     = hold.at(0);
          rates_valid      = hold.at(1) != 0.;
          hold_limit       = hold.at(2);
        }
    }



    template class HeatPhysicsModule<2>;
    template class HeatPhysicsModule<3>;
  } // namespace sph
} // namespace sphcast
