#ifndef sphcast_sph_heat_physics_module_h
#define sphcast_sph_heat_physics_module_h

#include <memory>
#include <sphcast/sph/heat/heat_settings.h>
#include <sphcast/sph/heat/thermal_solver.h>
#include <sphcast/sph/physics_module.h>
#include <string>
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

      /// 0.1 h^2 / max alpha [s].
      double
      max_time_step(const StepContext<dim> &ctx) const override;

      /// dH/dt on the current positions.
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
      /// m H of every particle whose enthalpy evolves, by index, as of the
      /// end of the last step (0 for the others) [J].
      std::vector<double> energy_by_index;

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
