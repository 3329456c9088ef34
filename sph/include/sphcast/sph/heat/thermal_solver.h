#ifndef sphcast_sph_thermal_solver_h
#define sphcast_sph_thermal_solver_h

#include <cstdint>
#include <functional>
#include <optional>
#include <sphcast/common/state_archive.h>
#include <sphcast/sph/heat/enthalpy_model.h>
#include <sphcast/sph/heat/heat_conduction_cleary1999.h>
#include <sphcast/sph/heat/heat_settings.h>
#include <sphcast/sph/heat/implicit_step_control.h>
#include <sphcast/sph/heat/thermal_energy_ledger.h>
#include <sphcast/sph/neighbour_search.h>
#include <sphcast/sph/particles.h>
#include <sphcast/sph/solidification/casting_outputs.h>
#include <vector>

namespace sphcast
{
  namespace sph
  {
    /**
     * Heat and solidification of the SPH melt: enthalpy per particle,
     * conduction by seed eq. (24) (HeatConductionCleary1999), T(H) and solid
     * fraction (EnthalpyModel), thermal walls, dendrite coherency, the energy
     * ledger and the casting outputs.
     *
     * Materials are found by the particle's material index: an index given
     * to set_material() uses that model; otherwise fluid and frozen
     * particles use the melt of the settings (with solidification when
     * enabled) and wall particles the wall material. Wall particles of a
     * material behave as set_wall_type() says (default: the settings' wall
     * type): held at their temperature (fixed; the temperature array holds
     * T_w, which the coupling may overwrite), behind an interfacial
     * coefficient, adiabatic, or conducting with their own enthalpy.
     *
     * A flow solver calls compute_rates() where it evaluates its forces
     * (the particles' enthalpy_rate is then dH/dt [W/kg]) and integrate()
     * where it updates positions; a scene at rest calls advance(). Either
     * way the time step must respect time_step_limit(). Nothing here moves a
     * particle: a thermal-only scene costs the conduction sum and nothing
     * else.
     */
    template <int dim>
    class ThermalSolver
    {
    public:
      /**
       * Solver for @p settings with smoothing length @p h [m] and @p kernel.
       * Throws std::invalid_argument for contradictory settings.
       */
      ThermalSolver(
        const HeatSettings &settings,
        double              h,
        ThermalKernel       kernel = ThermalKernel::cubic_spline_monaghan1992);

      /// The settings.
      const HeatSettings &
      settings() const
      {
        return heat_settings;
      }

      /// Use @p model for particles of material index @p material.
      void
      set_material(std::uint8_t material, const EnthalpyModel &model);

      /**
       * Wall particles of @p material behave as @p type, with
       * interfacial coefficient @p htc [W/(m^2 K)] for
       * ThermalWallType::heat_transfer_coefficient.
       */
      void
      set_wall_type(std::uint8_t material, ThermalWallType type, double htc);

      /// Threads of the rate and update loops; 0 (the default) for
      /// omp_get_max_threads(). Small scenes run on fewer (see
      /// HeatConductionCleary1999::set_n_threads()).
      void
      set_n_threads(const unsigned int n)
      {
        n_threads = n;
        conduction.set_n_threads(n);
      }

      /// Threads for a per-particle loop over @p n particles, by the rule of
      /// the conduction pass (HeatConductionCleary1999::team_size()).
      int
      team_size(std::size_t n) const;

      /// The enthalpy model of particle @p i.
      const EnthalpyModel &
      model(const Particles<dim> &particles, std::size_t i) const;

      /// The thermal role of particle @p i.
      ThermalRole
      role(const Particles<dim> &particles, std::size_t i) const;

      /**
       * Allocate the thermal arrays of @p particles and set every particle
       * to its initial state: fluid and frozen particles at the initial melt
       * temperature, walls at the wall temperature; then start the ledger.
       */
      void
      initialise(Particles<dim> &particles);

      /**
       * Set particle @p i to temperature @p T [K] in equilibrium (enthalpy
       * and solid fraction to match; at a plateau temperature, liquid).
       * Call restart_ledger() after changing initial temperatures.
       */
      void
      set_temperature(Particles<dim> &particles, std::size_t i, double T) const;

      /// Start the ledger from the current state (time unchanged).
      void
      restart_ledger(const Particles<dim> &particles);

      /**
       * Give particles [@p begin, @p end), just added (inflow), the
       * temperature @p T [K] and book their enthalpy as inflow. The thermal
       * arrays grow to n_particles() if they are shorter.
       */
      void
      initialise_added_particles(Particles<dim> &particles,
                                 std::size_t     begin,
                                 std::size_t     end,
                                 double          T);

      /// Book @p energy = sum m H [J] of particles removed from the scene
      /// (outflow) as leaving it.
      void
      account_removed_energy(double energy);

      /**
       * Evaluate dH/dt of every particle into `particles.enthalpy_rate`
       * [W/kg] and the heat into the walls. @p cells must be built on the
       * current positions with a cell size of at least support_radius().
       */
      void
      compute_rates(Particles<dim> &particles, const CellList<dim> &cells);

      /**
       * Advance the enthalpy by @p dt [s] with the rates of the last
       * compute_rates() (explicit Euler: the step is limited to far below
       * the diffusive stability bound anyway), update temperature and solid
       * fraction, freeze coherent particles, the ledger and the casting
       * outputs.
       */
      void
      integrate(Particles<dim> &particles, double dt);

      /// compute_rates() then integrate(): one step of a scene at rest.
      void
      advance(Particles<dim> &particles, const CellList<dim> &cells, double dt);

      /**
       * Heat terms evaluated outside the conduction sum (the melt–mould
       * exchange) that an implicit step must see: at the particles' current
       * temperatures, add their heat into `enthalpy_rate` [W/kg] and their
       * `-dQ_i/dT_i` [W/K] into the vector (indexed like the particles).
       */
      using ImplicitTerms =
        std::function<void(Particles<dim> &, std::vector<double> &)>;

      /// What solve_implicit() did.
      struct ImplicitSolveReport
      {
        /// Newton iterations.
        unsigned int newton_iterations = 0;
        /// Krylov (GMRES) iterations summed over the Newton iterations.
        unsigned int linear_iterations = 0;
        /// Largest residual left, `|H - H^n - dt dH/dt| / c_p` [K].
        double residual = 0.;
        /// Whether the residual met the Newton tolerance.
        bool converged = false;
      };

      /**
       * Backward Euler for the step @p dt [s] from the current state:
       * Newton on the enthalpies H of the active particles for
       * `H - H^n = dt dH/dt(T(H))`, with T(H) and the solid fraction from
       * the enthalpy model (latent heat exactly as in the explicit scheme),
       * the conduction sum, the walls and @p extra evaluated at the iterate.
       * The Jacobian holds the conductivities (conductance_graph()) and
       * dT/dH of each particle; its linear systems are solved by SUNDIALS'
       * GMRES with a Jacobi preconditioner; a step that raises the
       * residual is halved (at most four times).
       *
       * Leaves the temperatures and solid fractions at the solution and
       * the enthalpies at H^n: compute_rates() (and the other modules'
       * terms) then evaluate the heat at the solution and integrate()
       * adds it, so the step is exactly conservative and books its heat
       * where the explicit one does. @p cells as for compute_rates().
       */
      ImplicitSolveReport
      solve_implicit(Particles<dim>      &particles,
                     const CellList<dim> &cells,
                     double               dt,
                     const ImplicitTerms &extra = {});

      /**
       * The next implicit step [s] from its error control: the explicit
       * limit before the first one.
       */
      double
      implicit_time_step(const Particles<dim> &particles) const
      {
        // The explicit limit (a pass over the particles' properties) only
        // where no implicit step has planned the next one.
        return step_control.has_planned_step() ? step_control.next_step(0.) :
                                                 time_step_limit(particles);
      }

      /// The implicit step control.
      const ImplicitStepControl &
      implicit_step_control() const
      {
        return step_control;
      }

      /**
       * Largest stable step `C h^2 / max alpha` over the particles whose
       * enthalpy evolves, alpha = k/(rho c_p) [s]; +inf without any.
       */
      double
      time_step_limit(const Particles<dim> &particles) const;

      /// Viscosity of particle @p i [Pa s]: mu(T) of its material raised by
      /// the mushy viscosity model.
      double
      viscosity(const Particles<dim> &particles, std::size_t i) const;

      /// Mass-weighted mean solid fraction of the solidifying particles [-].
      double
      mean_solid_fraction(const Particles<dim> &particles) const;

      /// The energy ledger.
      const ThermalEnergyLedger &
      ledger() const
      {
        return energy;
      }

      /// The casting outputs (only filled with solidification).
      const CastingOutputs &
      casting_outputs() const
      {
        return outputs;
      }

      /// Time integrated so far [s].
      double
      time() const
      {
        return current_time;
      }

      /// Heat into the walls at the last compute_rates() [W].
      double
      wall_heat_rate() const
      {
        return last_wall_heat_rate;
      }

      /// Neighbour-search radius 2h [m].
      double
      support_radius() const
      {
        return conduction.support_radius();
      }

      /// Smoothing length h [m].
      double
      smoothing_length() const
      {
        return conduction.smoothing_length();
      }

      /// Particles frozen and remelted so far.
      std::size_t
      n_frozen() const
      {
        return frozen_count;
      }

      /**
       * Store the solver's own state under @p prefix (ends in '/'): the
       * energy ledger, the casting outputs, its clock, the last wall heat
       * rate and the frozen count. The particles' thermal arrays belong to
       * Particles (Simulation::save_state()); the per-step scratch is
       * rebuilt by the next compute_rates().
       */
      void
      save_state(StateArchive &archive, const std::string &prefix) const;

      /**
       * Conductivity k(T, f_s) [W/(m K)] of every particle at the last
       * compute_rates(), indexed like the particles; meaningful for active
       * particles only. A module that runs after the thermal solver in the
       * same step (the melt-mould exchange) reads the melt's k here instead
       * of evaluating the property model again.
       */
      const std::vector<double> &
      last_conductivity() const
      {
        return conductivity;
      }

      /**
       * The pairs of fluid melt with coupled walls (ThermalWallType::coupled)
       * that the last compute_rates() visited, in the cell list's order;
       * empty without coupled walls.
       */
      const std::vector<CoupledWallPair<dim>> &
      last_coupled_pairs() const
      {
        return coupled_pairs;
      }

      /// Restore what save_state() stored, into a solver set up with the
      /// same settings, materials and wall types.
      void
      load_state(const StateArchive &archive, const std::string &prefix);

    private:
      HeatSettings                              heat_settings;
      HeatConductionCleary1999<dim>             conduction;
      EnthalpyModel                             melt_model;
      EnthalpyModel                             wall_model;
      std::vector<std::optional<EnthalpyModel>> material_models;
      std::vector<ThermalWallType>              wall_types;
      std::vector<double>                       wall_htc;

      ThermalEnergyLedger energy;
      CastingOutputs      outputs;
      double              current_time        = 0.;
      double              last_wall_heat_rate = 0.;
      std::size_t         frozen_count        = 0;
      unsigned int        n_threads           = 0;

      // Scratch of the last compute_rates().
      std::vector<ThermalRole>          roles;
      std::vector<double>               conductivity;
      std::vector<double>               kirchhoff;
      std::vector<std::uint8_t>         want_gradient;
      std::vector<double>               heat_rate;
      std::vector<double>               wall_heat;
      std::vector<Vec<dim>>             gradient;
      std::vector<CoupledWallPair<dim>> coupled_pairs;

      // Implicit integration: its step control, the state at the start of
      // the step being solved (T and f_s for the casting outputs), the
      // enthalpy rates of the last step (the error estimate) and scratch.
      ImplicitStepControl step_control;
      ImplicitSolveReport implicit_report;
      bool                implicit_pending = false;
      std::vector<double> start_temperature;
      std::vector<double> start_solid_fraction;
      std::vector<double> previous_rate;
      ConductanceGraph    graph;

      /// Whether any material's walls are ThermalWallType::coupled.
      bool
      any_coupled_wall() const
      {
        for (const ThermalWallType t : wall_types)
          if (t == ThermalWallType::coupled)
            return true;
        return false;
      }

      double
      content(const Particles<dim> &particles) const;

      /// After a step of @p dt: the implicit step's error estimate to the
      /// step control (an explicit step restarts it), and the rates kept
      /// for the next estimate.
      void
      record_step_error(const Particles<dim> &particles, double dt);
    };
  } // namespace sph
} // namespace sphcast

#endif
