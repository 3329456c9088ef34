#ifndef sphcast_coupling_melt_mould_coupling_h
#define sphcast_coupling_melt_mould_coupling_h

#include <sphcast/coupling/energy_ledger.h>
#include <sphcast/coupling/mould_wall_exchange.h>
#include <sphcast/fem/mould_solver.h>
#include <sphcast/sph/simulation.h>
#include <sphcast/sph/heat_physics_module.h>

#include <memory>
#include <vector>

namespace sphcast
{
  namespace coupling
  {
    /// The coupling's input (`subsection Coupling`).
    struct CouplingSettings
    {
      /// SPH steps per FEM step K [-].
      unsigned int sph_steps_per_coupling_step = 10;
      /// Interfacial heat-transfer coefficient h(t) [W/(m^2 K)]; empty:
      /// perfect contact (h = infinity).
      sph::TimeTable heat_transfer_coefficient;
      /// Material index of the SPH wall particles that stand for the mould.
      std::uint8_t mould_material = 0;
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
     * The scheme is staggered (explicit): the melt sees the mould
     * temperatures of t^n for the whole step, which is stable while Dt is
     * below the interface's thermal time scale (measured in
     * docs/verification.md).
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
       * Couple @p simulation (whose wall particles of
       * settings.mould_material stand for the mould) with @p mould. Adds the
       * exchange module to the simulation; the thermal solver's module must
       * already be there, and its wall type for the mould material must be
       * adiabatic (checked).
       */
      MeltMouldCoupling(sph::Simulation<dim>                     &simulation,
                        std::shared_ptr<const sph::HeatPhysicsModule<dim>> thermal,
                        fem::MouldSolver<dim>                    &mould,
                        const CouplingSettings                   &settings);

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

      /// The exchange module.
      const MouldWallExchange<dim> &
      exchange() const
      {
        return *exchange_module;
      }

    private:
      sph::Simulation<dim>                     &sim;
      std::shared_ptr<const sph::HeatPhysicsModule<dim>> thermal;
      fem::MouldSolver<dim>                    &mould;
      CouplingSettings                          settings;
      std::shared_ptr<MouldWallExchange<dim>>   exchange_module;

      /// Ids of the mould wall particles, in sample order.
      std::vector<std::uint64_t> wall_ids;
      /// Sample index of each particle id (or -1).
      std::vector<long> sample_of_id;
      /// Interface point each sample deposits into.
      std::vector<unsigned int> interface_point_of_sample;
      /// Surface normal (into the cavity) at each sample.
      std::vector<sph::Vec<dim>> normal_of_sample;

      /// m H of each particle id at the start of a step [J].
      std::vector<double> energy_before;
      /// 1 where energy_before is set (2 once matched after the step).
      std::vector<std::uint8_t> present_before;

      EnergyLedger energy;
      double       total_interface_heat = 0.;
      double       last_rate            = 0.;

      /// Push the FEM state to the mould wall particles.
      void
      send_mould_state(const std::vector<double> &T,
                       const std::vector<double> &k);
      /// Heat per interface point from the exchange's accumulated heat.
      std::vector<double>
      collect_interface_heat() const;
    };
  } // namespace coupling
} // namespace sphcast

#endif
