#ifndef sphcast_sph_heat_physics_module_h
#define sphcast_sph_heat_physics_module_h

#include <limits>
#include <memory>
#include <sphcast/sph/heat/heat_settings.h>
#include <sphcast/sph/heat/implicit_heat_term.h>
#include <sphcast/sph/heat/thermal_solver.h>
#include <sphcast/sph/physics_module.h>
#include <string>
#include <utility>
#include <vector>

namespace sphcast
{
  namespace sph
  {
    /**
     * The SPH heat and solidification model as a PhysicsModule of
     * Simulation: a ThermalSolver on the simulation's particles and
     * neighbour search. Poured particles get the initial melt temperature;
     * particles removed by an outlet leave the energy ledger as outflow, so
     * that the ledger still closes to round-off.
     *
     * While the melt rests (past Flow/End time, or without flow) the
     * enthalpy is integrated as HeatSettings::integration_at_rest says; by
     * default implicitly (ThermalSolver::solve_implicit()), at the step of
     * its error control, which then sets the simulation's step
     * (controls_time_step()). Heat terms of other modules are seen by the
     * implicit step once registered (add_implicit_term()).
     */
    template <int dim>
    class HeatPhysicsModule : public PhysicsModule<dim>
    {
    public:
      /// Module for @p settings; the solver is built in initialise().
      explicit HeatPhysicsModule(const HeatSettings &settings);

      /// "heat_conduction_cleary1999".
      std::string
      name() const override;

      /// Build the solver with the scene's h and kernel, set the initial
      /// temperatures.
      void
      initialise(StepContext<dim> &ctx) override;

      /**
       * Explicit: `C h^2 / max alpha` [s]. Implicit (at rest): the error
       * control's next step, no longer than set_step_limit().
       */
      double
      max_time_step(const StepContext<dim> &ctx) const override;

      /// Whether the step starting at ctx.time is implicit (then its length
      /// is this module's, not the flow's largest step).
      bool
      controls_time_step(const StepContext<dim> &ctx) const override
      {
        return implicit_at(ctx);
      }

      /// Whether the melt rests at ctx.time and the settings integrate it
      /// implicitly there.
      bool
      implicit_at(const StepContext<dim> &ctx) const;

      /// Whether the settings integrate a resting melt of this scene
      /// implicitly (after initialise()).
      bool
      implicit_at_rest() const
      {
        return heat_settings.integration_at_rest ==
                 ThermalIntegration::implicit_euler ||
               (heat_settings.integration_at_rest ==
                  ThermalIntegration::automatic &&
                scene_flows);
      }

      /// Longest implicit step [s] (a coupling's own step control); +inf:
      /// none.
      void
      set_step_limit(const double limit)
      {
        step_limit = limit;
      }

      /// The next implicit step the error control asks for [s], before
      /// set_step_limit() (the explicit limit before the first one).
      double
      planned_implicit_step(const Particles<dim> &particles) const
      {
        return thermal->implicit_time_step(particles);
      }

      /// See @p term's heat in implicit steps (not owned; it must outlive
      /// the module, and also run as a module after this one).
      void
      add_implicit_term(ImplicitHeatTerm<dim> *term)
      {
        implicit_terms.push_back(term);
      }

      /// dH/dt on the current positions; an implicit step first solves for
      /// the step's end state.
      /**
       * Whether this step integrates the rates of an earlier step instead
       * of evaluating them (HeatSettings::evaluation_displacement): set by
       * compute_rates(), for the heat terms of other modules (the
       * melt-mould exchange), which hold theirs with it.
       */
      bool
      holds_rates() const
      {
        return holding;
      }

      /// Steps of this object's life that evaluated the rates, and that
      /// held them (not part of the state: a restart counts anew).
      std::pair<unsigned long, unsigned long>
      n_rate_steps() const
      {
        return {n_evaluated, n_held};
      }

      void
      compute_rates(StepContext<dim> &ctx) override;

      /// Advance enthalpy, solid fraction, coherency, ledger, outputs.
      void
      integrate(StepContext<dim> &ctx) override;

      /// Book the enthalpy of particles an outlet removed.
      void
      renumbered(const std::vector<std::uint32_t> &old_index_of_new) override;

      /// Poured particles at the initial melt temperature.
      void
      added(StepContext<dim> &ctx, std::size_t begin, std::size_t end) override;

      /// The solver's ledger, outputs and clock, and the energy cache.
      void
      save_state(StateArchive      &archive,
                 const std::string &prefix) const override;

      /// Restore what save_state() stored.
      void
      load_state(const StateArchive &archive,
                 const std::string  &prefix) override;

      /// The solver (after initialise()).
      const ThermalSolver<dim> &
      solver() const
      {
        return *thermal;
      }

      /// The solver, to set materials and wall types before the first step.
      ThermalSolver<dim> &
      solver()
      {
        return *thermal;
      }

    private:
      HeatSettings                        heat_settings;
      std::unique_ptr<ThermalSolver<dim>> thermal;
      double step_limit = std::numeric_limits<double>::infinity();
      /// Whether the scene has a flow phase (Flow/Enabled).
      bool                                 scene_flows = false;
      std::vector<ImplicitHeatTerm<dim> *> implicit_terms;
      /// m H of every particle whose enthalpy evolves, by index, as of the
      /// end of the last step (0 for the others) [J].
      std::vector<double> energy_by_index;
      /// The time of the last evaluation of the rates [s], the explicit
      /// step limit then [s], whether they may be held (no particle added
      /// or renumbered since), and whether this step holds them.
      double        evaluated_at = std::numeric_limits<double>::quiet_NaN();
      double        hold_limit   = 0.;
      bool          rates_valid  = false;
      bool          holding      = false;
      unsigned long n_evaluated = 0, n_held = 0;

      /// Whether the step of @p ctx may integrate the held rates.
      bool
      may_hold(const StepContext<dim> &ctx) const;

      void
      cache_energy(const Particles<dim> &particles);

      /// Particles::viscosity of the moving melt from
      /// ThermalSolver::viscosity() [Pa s]; no-op without the array.
      void
      update_viscosity(Particles<dim> &particles) const;
    };
  } // namespace sph
} // namespace sphcast

#endif
