#ifndef sphcast_sph_simulation_h
#define sphcast_sph_simulation_h

#include <cstddef>
#include <memory>
#include <sphcast/common/state_archive.h>
#include <sphcast/sph/indicators/free_surface_history.h>
#include <sphcast/sph/neighbour_search.h>
#include <sphcast/sph/particles.h>
#include <sphcast/sph/physics_module.h>
#include <sphcast/sph/scene_settings.h>
#include <string>
#include <utility>
#include <vector>

namespace sphcast
{
  namespace sph
  {
    /// Global quantities of a scene at one instant.
    struct Diagnostics
    {
      /// Kinetic, gravitational potential (relative to y = 0 or z = 0) and
      /// Tait elastic energy of the fluid [J] (per metre of depth in 2D).
      double kinetic_energy   = 0.;
      double potential_energy = 0.;
      double elastic_energy   = 0.;
      /// Energy stored by the wall contact force (WallContactForce) at the
      /// last force evaluation [J] (J/m in 2D); part of the conserved sum.
      double wall_contact_energy = 0.;
      /// Fluid mass ledger [kg] (kg/m in 2D): injected = initial fluid plus
      /// inlet emission; injected = inside + removed to round-off.
      double mass_injected = 0.;
      double mass_inside   = 0.;
      double mass_removed  = 0.;
      /// Fluid particles outside the domain or inside a wall at the last
      /// leak check.
      std::size_t n_leaked = 0;
      /// max over fluid of |rho/rho0 - 1| [-].
      double max_density_error = 0.;
      /**
       * Filled share of the fill region's fluid space [-]; 0 without one:
       * the share of its lattice sites (those the initial fill would take)
       * that have melt, fluid or frozen, closer than one particle spacing.
       */
      double fill_fraction = 0.;
      /**
       * Melt particles (fluid and frozen) inside the fill region over its
       * lattice sites [-]: its melt mass over rho0 times its fluid volume.
       * Below fill_fraction by the melt's volume error: a poured cavity
       * holds its sites to 1 % with the default interior summation, 6-7 %
       * short with continuity alone (SceneSettings::
       * interior_summation_interval = 0; docs/verification.md).
       */
      double fill_mass_fraction = 0.;
      /// Largest fluid speed [m/s].
      double max_speed = 0.;
    };

    /**
     * Weakly compressible SPH for the melt: continuity (seed eq. 16) with
     * delta-SPH density diffusion, momentum with the symmetric pressure term
     * and Cleary (eq. 17) or Morris viscosity, Tait equation of state
     * (eq. 21/22), gravity, dummy walls (Adami 2012) or repulsive walls
     * (Monaghan 1994), inlets, pistons and outlets, integrated with a
     * kick-drift-kick velocity Verlet scheme at an adaptive step.
     *
     * Further terms (heat, solidification) plug in as PhysicsModule objects
     * and share the neighbour search. Particle order changes (reordering by
     * cell, outflow); refer to particles by Particles::id across steps.
     */
    template <int dim>
    class Simulation
    {
    public:
      /**
       * Build the particles of @p settings: fluid blocks and filled cavities
       * on a lattice of spacing dp, wall layers along the walls.
       * @throws sphcast::InputError for bad geometry (open surface, no fluid
       *   space, absurd particle count, periodic extent not a multiple of dp).
       */
      explicit Simulation(const SceneSettings &settings);
      ~Simulation();

      /// Add a physics term; its initialise() runs now.
      void
      add_module(std::shared_ptr<PhysicsModule<dim>> module);

      /// One adaptive step; returns its size dt [s].
      double
      step();

      /// Physical time [s].
      double
      time() const;

      /// Completed steps.
      unsigned long
      n_steps() const;

      /// All particles.
      const Particles<dim> &
      particles() const;

      /// All particles, for the heat and coupling layers' thermal fields.
      Particles<dim> &
      particles();

      /// Number of fluid particles (moving melt).
      std::size_t
      n_fluid_particles() const;

      /// Energies, mass ledger, leaks, density error, fill fraction.
      Diagnostics
      diagnostics() const;

      /**
       * Record when melt first covers each lattice site of the fill region
       * (`Probes/Fill region`, a site covered as for the fill fraction):
       * the fill sequence, whose last sites are where vents and overflows
       * belong. The run calls it after every step (coupling step); without
       * a fill region it does nothing.
       */
      void
      record_fill_times();

      /// The fill region's fluid-space lattice sites and when melt first
      /// covered each.
      struct FillSequence
      {
        /// Site centres [m].
        std::vector<Vec<dim>> position;
        /// First covered [s]; NaN: not yet.
        std::vector<double> time;
      };

      /// The fill sequence recorded so far (record_fill_times()).
      FillSequence
      fill_sequence() const;

      /**
       * The free surface's history: each particle's time at the free
       * surface and where and how hot it was when fronts of melt met and
       * enclosed it (FreeSurfaceHistory). Kept where the scene has a fill
       * region (`Probes/Fill region`), sampled after every step in which
       * the melt may have moved half a particle spacing since the last
       * sample; nullptr without a fill region.
       */
      const FreeSurfaceHistory<dim> *
      free_surface_history() const;

      /**
       * Sample the free surface now (while the melt flows), so that the
       * exposure counts up to this time; the run calls it before its final
       * outputs. Does nothing without a fill region.
       */
      void
      record_free_surface();

      /**
       * Names of the terms that ran in the last step (or will run, before
       * the first), e.g. "continuity", "momentum", "viscosity_cleary1998",
       * "boundary_adami2012", "delta_sph_fourtakas2019", "gravity", then the
       * modules' names.
       */
      std::vector<std::string>
      physics() const;

      /// Point probe names, in input order.
      std::vector<std::string>
      probe_names() const;

      /// First time each point probe was wet (melt fraction >= 1/2,
      /// ProbeSet) [s]; NaN if not yet.
      std::vector<double>
      probe_arrival_times() const;

      /// Whether the scene has probes of any kind (point probes, wall
      /// pressure sensors, level gauges).
      bool
      has_probes() const;

      /// Column names with units of probe_values() (ProbeSet::
      /// column_names()): point probes, then wall sensors, then gauges.
      std::vector<std::string>
      probe_columns() const;

      /**
       * Every probe's values now (ProbeSet::evaluate()), on the positions
       * of the last step. Costs one kernel sum per sample point; call it
       * when a row is written.
       */
      std::vector<double>
      probe_values() const;

      /// Smoothing length h [m] (h0 under a variable smoothing length).
      double
      smoothing_length() const;

      /// Per-particle smoothing lengths of seed eq. 20 at the last
      /// neighbour search, in particles() order [m]; empty at fixed h.
      const std::vector<double> &
      smoothing_lengths() const;

      /// Particle spacing dp [m].
      double
      particle_spacing() const;

      /**
       * Lower and upper corner of the box a fluid particle must stay in
       * (the leak check) [m]: the scene's `domain`, or the geometry's box
       * grown by 10 % plus the wall layers.
       */
      std::pair<Vec<dim>, Vec<dim>>
      domain() const;

      /// Sound speed c0 in use [m/s].
      double
      sound_speed() const;

      /// Cleary factor xi in use [-].
      double
      cleary_xi() const;

      /// The neighbour search on the current positions.
      const CellList<dim> &
      cell_list() const;

      /// Bytes held per particle (particles, cell list, scratch).
      double
      bytes_per_particle() const;

      /// Neighbour pairs visited in the last rate evaluation.
      std::size_t
      n_interactions() const;

      /// The scene.
      const SceneSettings &
      settings() const;

      /**
       * Store the complete state of the scene under "sph/...": every
       * particle array in its current order, time, step count, last step
       * size, inlet emission state, mass ledger, leak count, probe arrival
       * times, and each module's state (PhysicsModule::save_state() under
       * "sph/modules/INDEX_NAME/"). What the constructor derives from the
       * settings (lattice, inlet cross-sections, sound speed, fill
       * capacity) is not stored; load_state() checks it instead.
       */
      void
      save_state(StateArchive &archive) const;

      /**
       * Restore a state that save_state() stored, into a simulation built
       * from the same settings with the same modules added in the same
       * order (each after its own initialise()). Continuing then is bitwise
       * identical to continuing the simulation that saved (same thread
       * count). Throws std::runtime_error for a state of another scene.
       */
      void
      load_state(const StateArchive &archive);

    private:
      class Implementation;
      std::unique_ptr<Implementation> impl;
    };
  } // namespace sph
} // namespace sphcast

#endif
