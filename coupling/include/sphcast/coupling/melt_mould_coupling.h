#ifndef sphcast_coupling_melt_mould_coupling_h
#define sphcast_coupling_melt_mould_coupling_h

#include <array>
#include <limits>
#include <memory>
#include <sphcast/coupling/energy_ledger.h>
#include <sphcast/coupling/interface_footprints.h>
#include <sphcast/coupling/mould_wall_exchange.h>
#include <sphcast/fem/mould_solver.h>
#include <sphcast/sph/heat/heat_physics_module.h>
#include <sphcast/sph/simulation.h>
#include <vector>

namespace sphcast
{
  namespace coupling
  {
    /// How a coupling step closes the melt–mould interface.
    enum class CouplingScheme
    {
      /**
       * Staggered (explicit): the melt sees the mould temperatures of t^n
       * for the whole coupling step. One SPH pass and one FEM step per
       * coupling step; stable while the step is short against the
       * interface's discrete time scale (docs/verification.md).
       */
      explicit_staggered,
      /**
       * Implicit (backward Euler in the coupling): fixed-point iterations
       * with Aitken-accelerated relaxation on the mould temperatures the
       * melt sees, until they equal the mould's temperatures at t^{n+1}
       * that the melt's own heat produces. For stiff interfaces (high
       * IHTC, chills). Each iteration goes back to an in-memory snapshot
       * (StateArchive) of the simulation, its modules, the mould and the
       * coupling taken at t^n and redoes the K SPH sub-steps (flow,
       * inflow, outflow, solidification included) and the FEM step.
       */
      implicit_fixed_point,
      /**
       * Chosen step by step from the stiffness sigma of the interface (the
       * share of the melt–mould temperature difference that the mould closes
       * in one coupling step, measured on the step just taken): staggered
       * while sigma stays below 1 (at sigma = 1 the staggered scheme starts
       * to overshoot), implicit from there on, back to staggered below 1/2.
       */
      automatic
    };

    /// The coupling's input (`subsection Coupling`).
    struct CouplingSettings
    {
      /**
       * SPH steps per FEM step K [-]; 0 (the default): chosen by the
       * coupling from an estimate of its own error and the stiffness of
       * the melt-mould loop, at most max_sph_steps_per_coupling_step where
       * that is given (MeltMouldCoupling).
       */
      unsigned int sph_steps_per_coupling_step = 0;
      /// Largest K the error control may choose [-]; 0 (the default): no
      /// bound but its own (the estimate, the loop's stiffness, the step's
      /// ends, the redo of a step far off its tolerance).
      unsigned int max_sph_steps_per_coupling_step = 0;
      /// The most SPH steps a coupling step takes: the fixed K, or the
      /// bound on the error control's (0: none).
      unsigned int
      sub_steps_at_most() const
      {
        return sph_steps_per_coupling_step > 0 ?
                 sph_steps_per_coupling_step :
                 max_sph_steps_per_coupling_step;
      }
      /**
       * Error control: the local error of a coupling step allowed in the
       * cavity-wall temperatures, as a share of the melt–mould temperature
       * difference Delta T (the melt's initial temperature less the mould's
       * coldest cavity wall at the start) [-].
       */
      double interface_tolerance = 0.005;
      /**
       * Longest coupling step [s]: a step also ends once it has lasted this
       * long (0: no limit, K steps only). The explicit scheme holds the
       * mould temperature the melt sees for a whole step, so the step must
       * stay short against the interface nodes' response time
       * (capacity / conductance, ~3 s for sand behind h = 500); a resting,
       * thermal-only melt takes the heat's step (~1e-2 s) and K = 200 of
       * them would make a 2 s step.
       */
      double max_coupling_step = 0.;
      /// Interfacial heat-transfer coefficient h(t) [W/(m^2 K)]; empty:
      /// perfect contact (h = infinity).
      sph::TimeTable heat_transfer_coefficient;
      /// Material index of the SPH wall particles that stand for the mould.
      std::uint8_t mould_material = 0;
      /**
       * Material index that wall particles of mould_material outside the
       * mould get (a lid, a riser wall, the container above the mould): they
       * keep the heat settings' wall type (fixed temperature, IHTC, ...)
       * instead of becoming mould walls. Must differ from mould_material.
       */
      std::uint8_t other_wall_material = 1;
      /// Explicit (staggered), implicit (fixed-point) or chosen by the
      /// interface's stiffness.
      CouplingScheme scheme = CouplingScheme::automatic;
      /// Implicit: initial relaxation factor omega_0 of the fixed point
      /// (Aitken adapts it from the second iteration on) [-], in (0, 1].
      double relaxation = 0.5;
      /// Implicit: iteration limit per coupling step.
      unsigned int max_iterations = 30;
      /// Implicit: stop when the largest change of a mould temperature seen
      /// by the melt is below this [K].
      double tolerance = 1e-3;
    };

    /**
     * The melt–mould coupling: SPH melt (sph::Simulation with its
     * sph::ThermalSolver) and FEM mould (fem::MouldSolver) advanced together
     * by coupling steps of K SPH sub-steps.
     *
     * One coupling step (t^n to t^n + Dt, Dt the sum of the sub-steps):
     *  1. the FEM temperature and conductivity at every mould wall particle
     *     go to the SPH side;
     *  2. K SPH steps; MouldWallExchange books the heat of every melt–mould
     *     pair on its wall particle;
     *  3. the heat of each wall particle goes to the mould interface point
     *     nearest to it, and fem::MouldSolver::set_interface_heat() deposits
     *     it as a boundary load: what the melt lost is what the mould gets;
     *  4. one FEM step of Dt;
     *  5. the energy ledger.
     * Only wall particles with melt neighbours exchange heat, so a cavity
     * that fills from empty heats the mould only where the melt is.
     *
     * The explicit (staggered) scheme lets the melt see the mould
     * temperatures of t^n for the whole step, which is stable while Dt is
     * below the interface's discrete thermal time scale (measured in
     * docs/verification.md); the implicit scheme iterates steps 1-4 until
     * the melt sees the mould temperatures of t^{n+1} (CouplingScheme).
     *
     * The mould is static: the wall particles, their FEM sample points and
     * their interface points are set up once. Serial in MPI for now (the
     * SPH side is shared-memory parallel).
     */
    template <int dim>
    class MeltMouldCoupling
    {
    public:
      /**
       * Couple @p simulation with @p mould. Adds the exchange module to the
       * simulation; the thermal solver's module must already be there, and
       * its wall type for settings.mould_material must be adiabatic
       * (checked).
       *
       * Wall particles of settings.mould_material become mould walls when
       * they lie in the mould: behind the mould surface at their nearest
       * interface point (less than dp/2 in front of it) and no farther from
       * it than the kernel support 2h plus dp plus the largest face extent
       * an interface point stands for (its weight; square root in 3D). The
       * others (a lid above the melt, walls beside the mould) are re-tagged to
       * settings.other_wall_material and given the heat settings' wall type,
       * so that they act as the thermal walls the input asks for.
       *
       * The implicit scheme rolls the mould back to a snapshot, which
       * needs a fixed mould mesh: given @p mould_settings (the settings
       * @p mould was built from), adaptive refinement is refused here with
       * std::invalid_argument, else by the first snapshot.
       */
      MeltMouldCoupling(sph::Simulation<dim>                        &simulation,
                        std::shared_ptr<sph::HeatPhysicsModule<dim>> thermal,
                        fem::MouldSolver<dim>                       &mould,
                        const CouplingSettings                      &settings,
                        const fem::MouldSettings *mould_settings = nullptr);

      ~MeltMouldCoupling();

      /**
       * One coupling step; returns its length Dt [s]. The step ends early,
       * after the SPH step that reaches @p until [s] (the end of a run), so
       * that a run ends within an SPH step of its end time whatever K.
       */
      double
      step(double until = std::numeric_limits<double>::infinity());

      /// Time [s] (the SPH and FEM clocks agree after every step).
      double
      time() const;

      /// The energy ledger.
      const EnergyLedger &
      ledger() const
      {
        return energy;
      }

      /// Energy of the melt: sum m H less net inflow plus heat to other
      /// thermal walls [J].
      double
      melt_energy() const;

      /// Heat deposited into the mould through the interface so far [J].
      double
      interface_heat() const
      {
        return total_interface_heat;
      }

      /// Mean heat flow into the mould over the last coupling step [W].
      double
      last_interface_heat_rate() const
      {
        return last_rate;
      }

      /// Number of mould wall particles.
      std::size_t
      n_mould_wall_particles() const
      {
        return wall_ids.size();
      }

      /// Number of wall particles re-tagged as other (non-mould) walls.
      std::size_t
      n_other_wall_particles() const
      {
        return n_other_walls;
      }

      /// Number of mould wall particles outside the mould's mesh, which
      /// read the mould at their interface point.
      std::size_t
      n_mould_walls_outside_mesh() const
      {
        return n_samples_outside_mesh;
      }

      /**
       * Heat deposited into the mould through each interface point since
       * the start [J] (J/m in 2D), in the order of
       * fem::MouldSolver::interface_points(): zero where no melt has been.
       */
      const std::vector<double> &
      interface_heat_by_point() const
      {
        return heat_by_point;
      }

      /// SPH steps the next coupling step takes at most (K) [-].
      unsigned int
      n_sub_steps() const
      {
        return current_sub_steps;
      }

      /// Whether the next coupling step is implicit (the scheme chosen,
      /// or the one automatic picked).
      bool
      next_step_implicit() const
      {
        return current_implicit;
      }

      /// Estimated local error of the last coupling step in the cavity-wall
      /// temperature over Delta T [-] (what the error control compares with
      /// CouplingSettings::interface_tolerance).
      double
      last_error_estimate() const
      {
        return last_error;
      }

      /// Stiffness of the last coupling step: the largest share of the
      /// driving melt–mould temperature difference that the mould closed in
      /// it [-].
      double
      last_stiffness() const
      {
        return last_sigma;
      }

      /// Coupling steps taken implicitly so far (any scheme).
      unsigned long
      n_implicit_steps() const
      {
        return implicit_steps;
      }

      /// Coupling steps redone with fewer SPH steps because their error
      /// estimate was far above the tolerance.
      unsigned long
      n_rejected_steps() const
      {
        return rejected_steps;
      }

      /// The most SPH steps one coupling step has taken [-].
      unsigned int
      max_sub_steps_taken() const
      {
        return max_steps_taken;
      }

      /// The temperature difference Delta T the error control scales with [K].
      double
      reference_temperature_difference() const
      {
        return delta_T_ref;
      }

      /// Implicit scheme: fixed-point iterations (passes from the snapshot)
      /// of the last coupling step; 0 for the explicit scheme.
      unsigned int
      last_iterations() const
      {
        return last_iteration_count;
      }

      /// Implicit scheme: coupling steps that reached max_iterations
      /// without meeting the tolerance.
      unsigned int
      n_unconverged_steps() const
      {
        return unconverged_steps;
      }

      /// Implicit scheme: largest residual max |T_mould(t^{n+1}) - T_seen|
      /// at the end of the last coupling step's iterations [K].
      double
      last_residual() const
      {
        return last_fixed_point_residual;
      }

      /// Implicit scheme: fixed-point iterations summed over all coupling
      /// steps.
      unsigned long
      total_iterations() const
      {
        return total_iteration_count;
      }

      /// Implicit scheme: the most iterations any coupling step took.
      unsigned int
      max_iterations_per_step() const
      {
        return max_iteration_count;
      }

      /// The exchange module.
      const MouldWallExchange<dim> &
      exchange() const
      {
        return *exchange_module;
      }

      /**
       * Store the coupling's own state under "coupling/...": the energy
       * ledger, the interface heat totals (overall and per interface point),
       * the last heat rate and the implicit scheme's iteration statistics.
       * The simulation (sph::Simulation::save_state(), which includes the
       * exchange module) and the mould (fem::MouldSolver::save_state()) are
       * saved by their owners; a checkpoint holds all three.
       */
      void
      save_state(StateArchive &archive) const;

      /**
       * Restore what save_state() stored, into a coupling constructed like
       * the one that saved (same scene, mould and settings); restore the
       * simulation and the mould too.
       */
      void
      load_state(const StateArchive &archive);

    private:
      sph::Simulation<dim>                        &sim;
      std::shared_ptr<sph::HeatPhysicsModule<dim>> thermal;
      fem::MouldSolver<dim>                       &mould;
      CouplingSettings                             settings;
      std::shared_ptr<MouldWallExchange<dim>>      exchange_module;

      /// Ids of the mould wall particles, in sample order.
      std::vector<std::uint64_t> wall_ids;
      /// Sample index of each particle id (or -1).
      std::vector<long> sample_of_id;
      /// Interface point nearest to each sample.
      std::vector<unsigned int> interface_point_of_sample;
      /// The interface points each sample's heat is spread over.
      std::unique_ptr<InterfaceFootprints<dim>> footprints;
      /// Surface normal (into the cavity) at each sample.
      std::vector<sph::Vec<dim>> normal_of_sample;

      /// H of each particle id at the start of a step [J/kg].
      std::vector<double> energy_before;
      /// m of each particle id at the start of a step [kg] (kg/m in 2D).
      std::vector<double> mass_before;
      /// 1 where energy_before is set (2 once matched after the step).
      std::vector<std::uint8_t> present_before;

      EnergyLedger        energy;
      double              total_interface_heat = 0.;
      double              last_rate            = 0.;
      std::vector<double> heat_by_point;
      std::size_t         n_other_walls          = 0;
      std::size_t         n_samples_outside_mesh = 0;

      // --- step control ---
      /// K of the next coupling step.
      unsigned int current_sub_steps = 1;
      /// Whether the next coupling step is implicit.
      bool current_implicit = false;
      /// Delta T of the error control [K].
      double delta_T_ref = 1.;
      /// Change of every sample's temperature over the last coupling step
      /// [K], and that step's length [s] (0: none yet).
      std::vector<double> last_change;
      /// Change of every interface point's temperature over the last
      /// coupling step [K], and the heat each got in the last pass [J].
      std::vector<double> last_wall_change, last_point_heat;
      double              last_step_length = 0.;
      /// At rest with the implicit heat step: each coupling step is one
      /// SPH step, and the error control chooses its length instead of K
      /// [s] (+inf: the heat's own step).
      double step_length_limit = std::numeric_limits<double>::infinity();
      /// Whether the coupling step starting now is one implicit heat step
      /// of a length the error control chooses.
      bool
                    chooses_length() const;
      unsigned int  last_steps_taken = 0;
      double        last_error       = 0.;
      double        last_sigma       = 0.;
      unsigned long implicit_steps   = 0;
      unsigned long rejected_steps   = 0;
      unsigned int  max_steps_taken  = 0;

      // --- implicit scheme ---
      unsigned int  last_iteration_count      = 0;
      unsigned int  unconverged_steps         = 0;
      double        last_fixed_point_residual = 0.;
      unsigned long total_iteration_count     = 0;
      unsigned int  max_iteration_count       = 0;

      /// The wall sample particle @p i of @p p stands for, or -1.
      long
      sample_of(const sph::Particles<dim> &p, const std::size_t i) const
      {
        return p.id[i] < sample_of_id.size() ? sample_of_id[p.id[i]] : -1;
      }
      /// Push mould temperatures @p T and conductivities @p k (one per wall
      /// sample) to the mould wall particles of @p p.
      void
      send_mould_state(sph::Particles<dim>       &p,
                       const std::vector<double> &T,
                       const std::vector<double> &k);
      /// Per interface point the sum of @p per_particle over the mould wall
      /// particles of @p p that stand for it (the exchange's accumulated
      /// heat: the heat per point).
      std::vector<double>
      collect_interface_heat(const sph::Particles<dim> &p,
                             const std::vector<double> &per_particle) const;
      /// The coupling step proper with the melt seeing @p T_seen [K]
      /// (conductivities @p k_seen [W/(m K)]): at most @p sub_steps SPH
      /// steps, the heat into the mould, one FEM step, the ledger.
      double
      advance_with(const std::vector<double> &T_seen,
                   const std::vector<double> &k_seen,
                   unsigned int               sub_steps);
      /// The `until` of the step in progress [s].
      double step_until = std::numeric_limits<double>::infinity();
      /// One coupling step of at most @p sub_steps SPH steps from the mould
      /// temperatures @p T and conductivities @p k of its start, staggered
      /// or implicit; returns its length [s].
      double
      advance_scheme(bool                       implicit,
                     unsigned int               sub_steps,
                     const std::vector<double> &T,
                     const std::vector<double> &k,
                     const StateArchive        &start);
      /// Implicit: the fixed-point iterations of one coupling step from
      /// the snapshot @p start of its beginning.
      double
      advance_implicit(unsigned int               sub_steps,
                       const std::vector<double> &T,
                       const std::vector<double> &k,
                       const StateArchive        &start);
      /// The staggered scheme's mould temperatures for the melt: @p T of
      /// the step's start moved to the step's midpoint by the last step's
      /// change.
      std::vector<double>
      predicted_midpoint(const std::vector<double> &T,
                         double                     planned_ratio) const;
      /// Whether the melt flows now (new melt–mould contacts can appear).
      bool
      melt_flows() const;
      /**
       * The error estimate and the stiffness of the coupling step just
       * taken from the sample temperatures @p T_start and the interface
       * temperatures @p T_wall_start of its start (@p n_taken SPH steps, length
       * @p dt, implicit or not); sets last_error and last_sigma, returns
       * the changes of the sample temperatures, and those of the interface
       * points in @p wall_change.
       */
      std::vector<double>
      assess_step(const std::vector<double> &T_start,
                  const std::vector<double> &T_wall_start,
                  double                     dt,
                  bool                       implicit,
                  unsigned int               n_taken,
                  std::vector<double>       &wall_change);
      /**
       * The stiffness of the melt-mould loop over the step just taken
       * (length @p dt [s]): the share of a change of the temperature the
       * melt sees that comes back to it through the mould within the step
       * (docs/model.md, Sub-stepping). 0 where the mould cannot say (ARKODE,
       * nothing exchanged).
       */
      double
      loop_stiffness(double dt);
      /// K (or the length) and scheme of the next step from the assessed
      /// one (@p n_taken SPH steps over @p dt [s], implicit or not).
      void
      choose_next_step(unsigned int n_taken, bool implicit, double dt);
      /// Whether any melt exchanged heat with the mould in the step last
      /// assessed.
      bool last_step_exchanged = false;
      /// SPH steps of the last pass of advance_with().
      unsigned int last_pass_steps = 0;
      /// Implicit: simulation, mould and coupling into @p snapshot.
      void
      save_snapshot(StateArchive &snapshot) const;
      /// Implicit: back to @p snapshot.
      void
      load_snapshot(const StateArchive &snapshot);
    };
  } // namespace coupling
} // namespace sphcast

#endif
