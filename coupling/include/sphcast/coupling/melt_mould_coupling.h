#ifndef sphcast_coupling_melt_mould_coupling_h
#define sphcast_coupling_melt_mould_coupling_h

#include <array>
#include <memory>
#include <sphcast/coupling/energy_ledger.h>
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
      implicit_fixed_point
    };

    /// The coupling's input (`subsection Coupling`).
    struct CouplingSettings
    {
      /// SPH steps per FEM step K [-].
      unsigned int sph_steps_per_coupling_step = 10;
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
      /// Explicit (staggered) or implicit (fixed-point) coupling.
      CouplingScheme scheme = CouplingScheme::explicit_staggered;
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

      /// One coupling step; returns its length Dt [s].
      double
      step();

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
      /// Interface point each sample deposits into.
      std::vector<unsigned int> interface_point_of_sample;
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

      // --- implicit scheme ---
      unsigned int  last_iteration_count      = 0;
      unsigned int  unconverged_steps         = 0;
      double        last_fixed_point_residual = 0.;
      unsigned long total_iteration_count     = 0;
      unsigned int  max_iteration_count       = 0;

      /// Push mould temperatures @p T and conductivities @p k (one per wall
      /// sample) to the mould wall particles of @p p.
      void
      send_mould_state(sph::Particles<dim>       &p,
                       const std::vector<double> &T,
                       const std::vector<double> &k);
      /// Heat per interface point from the exchange's accumulated heat on
      /// the particles @p p.
      std::vector<double>
      collect_interface_heat(const sph::Particles<dim> &p) const;
      /// The coupling step proper with the melt seeing @p T_seen [K]
      /// (conductivities @p k_seen [W/(m K)]): K SPH sub-steps, the heat
      /// into the mould, one FEM step, the ledger.
      double
      advance_with(const std::vector<double> &T_seen,
                   const std::vector<double> &k_seen);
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
