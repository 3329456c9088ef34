#ifndef sphcast_coupling_energy_ledger_h
#define sphcast_coupling_energy_ledger_h

#include <vector>

namespace sphcast
{
  namespace coupling
  {
    /**
     * The energy ledger of a coupled run. Every coupling step records the
     * change of the melt's energy, the change of the mould's stored energy
     * and the heat that left the system through outer boundaries; heat that
     * crosses the melt–mould interface must appear on both sides, so
     *
     *   |dE_melt + dE_mould + Q_out| / max(|dE_melt|, |dE_mould|) ~ 1e-16
     *
     * (Q_out > 0 for heat leaving). The worst step and the whole run are
     * reported in summary.json. Energies in J (per metre of depth in 2D).
     */
    class EnergyLedger
    {
    public:
      /// Start the ledger from the initial energies [J].
      void
      start(double melt_energy, double mould_energy);

      /**
       * Record one coupling step ending with @p melt_energy and
       * @p mould_energy [J], during which @p outer_heat_loss [J] left through
       * boundaries other than the interface (mould outer surface, thermal
       * walls of the melt). Returns the step's relative imbalance.
       */
      double
      record(double melt_energy, double mould_energy, double outer_heat_loss);

      /// Largest relative imbalance of any step so far [-].
      double
      max_step_relative_error() const
      {
        return max_step_error;
      }

      /// Relative imbalance of the whole run so far [-].
      double
      run_relative_error() const;

      /// Heat the melt has lost since start() [J].
      double
      melt_energy_change() const
      {
        return melt_now - melt_start;
      }

      /// Heat the mould has gained since start() [J].
      double
      mould_energy_change() const
      {
        return mould_now - mould_start;
      }

      /// Heat lost through outer boundaries since start() [J].
      double
      outer_heat_loss() const
      {
        return total_outer_loss;
      }

      /// Number of steps recorded.
      unsigned int
      n_steps() const
      {
        return steps;
      }

    private:
      double       melt_start = 0., mould_start = 0.;
      double       melt_now = 0., mould_now = 0.;
      double       total_outer_loss = 0.;
      double       max_step_error   = 0.;
      unsigned int steps            = 0;
    };
  } // namespace coupling
} // namespace sphcast

#endif
