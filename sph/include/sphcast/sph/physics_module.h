#ifndef sphcast_sph_physics_module_h
#define sphcast_sph_physics_module_h

#include <cstddef>
#include <cstdint>
#include <limits>
#include <sphcast/common/state_archive.h>
#include <sphcast/sph/neighbour_search.h>
#include <sphcast/sph/particles.h>
#include <string>
#include <vector>

namespace sphcast
{
  namespace sph
  {
    struct SceneSettings;

    /// Cell-list group of the fluid particles in StepContext::cells.
    constexpr unsigned int fluid_cell_group = 0;
    /// Cell-list group of every other particle (walls, frozen melt, inlet
    /// buffer) in StepContext::cells.
    constexpr unsigned int boundary_cell_group = 1;

    /**
     * What a physics module sees during one step: the particles, the cell
     * list built on their current positions (valid during compute_rates();
     * query radius at most support_radius) and the scene's constants.
     */
    template <int dim>
    struct StepContext
    {
      /// All particles (fluid, wall, frozen, inlet buffer).
      Particles<dim> &particles;
      /// Cell list on particles.position, cell edge >= support_radius.
      const CellList<dim> &cells;
      /// The scene as read from the input.
      const SceneSettings &settings;
      /// Smoothing length h [m].
      double h;
      /// Kernel support radius 2h [m].
      double support_radius;
      /// Particle spacing dp [m].
      double particle_spacing;
      /// Time at the start of the step [s].
      double time;
      /// Step size [s]; 0 before the first step (initialise()).
      double time_step;
      /// Number of completed steps.
      unsigned long step;
    };

    /**
     * A physics term that rides on the flow solver's particles and neighbour
     * search (heat conduction, solidification, coupling). Simulation::step()
     * calls, in this order:
     *  1. max_time_step() of every module (the step is the minimum with the
     *     flow's limits);
     *  2. the flow's kick-drift (skipped when the flow is disabled), inflow,
     *     outflow and reordering; renumbered()/added() when particles moved in
     *     memory or appeared;
     *  3. the neighbour search on the new positions, the flow's rates and
     *     add_accelerations() of every module, then compute_rates() of
     *     every module;
     *  4. the flow's final kick, then integrate() of every module.
     * A thermal-only scene (flow disabled) runs 1, 3 and 4 with no
     * continuity/momentum work; the cell list is then built once and reused
     * while no particle moves.
     */
    template <int dim>
    class PhysicsModule
    {
    public:
      virtual ~PhysicsModule() = default;

      /// Name of the term for Simulation::physics(), e.g. "heat_conduction".
      virtual std::string
      name() const = 0;

      /// Called once when the module is added (time_step = 0).
      virtual void
      initialise(StepContext<dim> &)
      {}

      /// Largest stable step for this term [s]; +inf when it imposes none.
      virtual double
      max_time_step(const StepContext<dim> &) const
      {
        return std::numeric_limits<double>::infinity();
      }

      /**
       * Whether this term sets the length of the step starting at
       * ctx.time itself (an implicit scheme with its own error control):
       * the flow's largest step (SceneSettings::max_time_step) then does
       * not bound it. The default: no.
       */
      virtual bool
      controls_time_step(const StepContext<dim> &) const
      {
        return false;
      }
      /**
       * A force of this term: add its acceleration [m/s^2] to
       * `particles.acceleration` of the particles it acts on, on the
       * current positions and (half-kicked) velocities; the cell list is
       * valid. Runs right after the flow's own forces (pressure, viscosity,
       * walls, gravity) and before the final kick, so the sum serves both
       * halves of the kick and the step's force limit; also once when the
       * module is added to a flowing scene. Only with the flow on; the
       * default adds nothing. A new force (surface tension, a drag, an
       * electromagnetic stirring term) is a module that overrides this.
       * Flow/Gravity is not such a force: Adami's wall pressure and
       * Fourtakas' density diffusion use it too, which a module's force
       * does not enter.
       */
      virtual void
      add_accelerations(StepContext<dim> &)
      {}

      /// Rates on the current positions; the cell list is valid.
      virtual void
      compute_rates(StepContext<dim> &)
      {}

      /// Advance the module's fields by ctx.time_step.
      virtual void
      integrate(StepContext<dim> &)
      {}

      /**
       * Particles were permuted or removed: new index k holds the particle
       * that had index old_index_of_new[k]. Particles' own arrays (thermal
       * ones included) are already renumbered; only state a module keeps
       * outside Particles needs this.
       */
      virtual void
      renumbered(const std::vector<std::uint32_t> & /*old_index_of_new*/)
      {}

      /// Particles [begin, end) were just emitted by an inlet (set their
      /// thermal state: the pouring temperature).
      virtual void
      added(StepContext<dim> &, std::size_t /*begin*/, std::size_t /*end*/)
      {}

      /**
       * Store whatever state of the module outside Particles a continued
       * run needs (ledgers, per-particle arrays, records) under names that
       * begin with @p prefix (which ends in '/'). Simulation::save_state()
       * calls it; the default is a module without state.
       */
      virtual void
      save_state(StateArchive & /*archive*/,
                 const std::string & /*prefix*/) const
      {}

      /**
       * Restore what save_state() stored under @p prefix. Runs after the
       * particles are restored, on a module set up (initialise()) exactly
       * as the one that saved; a restored module continues bitwise.
       */
      virtual void
      load_state(const StateArchive & /*archive*/,
                 const std::string & /*prefix*/)
      {}
    };
  } // namespace sph
} // namespace sphcast

#endif
