#ifndef sphcast_coupling_energy_ledger_h
#define sphcast_coupling_energy_ledger_h

#include <sphcast/common/state_archive.h>
#include <string>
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
     *   |dE_melt + dE_mould + Q_out| / max(|dE_melt|, |dE_mould|, |Q_out|,
     *                                        heat moved) ~ 1e-16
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
       * Record one coupling step: the melt's energy changed by
       * @p melt_change, the mould's by @p mould_change, and
       * @p outer_heat_loss left through boundaries other than the interface
       * (mould outer surface, cooling channels, other thermal walls) [J].
       * The changes are passed, not the energies, because the difference of
       * two large sums loses the digits that the ledger is about: a melt
       * holding 1e6 J exchanging 1 J per step would otherwise be checked to
       * 1e-10 only.
       *
       * The imbalance is relative to the largest energy that moved in the
       * step: the three changes and @p exchanged, the gross heat that
       * crossed the interface and the outer boundaries or was poured in
       * [J] (>= 0). A
       * steady through-flow (heat in at a lid, through melt and mould, out
       * at the mould's base) changes neither body's energy, and its net
       * outer loss is a difference of two large flows; only the heat that
       * moved gives the ledger a scale there. Returns the step's relative
       * imbalance.
       */
      double
      record(double melt_change,
             double mould_change,
             double outer_heat_loss,
             double exchanged = 0.);

      /**
       * Record the interface closure of the step just recorded: the melt's
       * loss to the mould, @p melt_loss_to_mould [J] (its energy change
       * less what other thermal walls took and what was poured in, sign
       * flipped), against the heat deposited on the mould, @p deposited
       * [J], relative to the larger of the two and @p subtracted, the
       * poured-in enthalpy and other walls' heat taken off the melt's
       * change [J] (>= 0; their round-off enters the loss). Both sides are
       * sums of exchanged quantities, free of the stored
       * totals, so they agree to round-off of the exchange itself; the
       * mould's stored energy, by contrast, is resolved only to about 1e-16
       * of its whole content (its temperatures are doubles in K), which
       * bounds record()'s imbalance on a step that exchanges little
       * (first contact). Returns the relative closure error.
       */
      double
      record_interface(double melt_loss_to_mould,
                       double deposited,
                       double subtracted = 0.);

      /// Largest relative imbalance of any step so far [-].
      double
      max_step_relative_error() const
      {
        return max_step_error;
      }

      /// Largest absolute imbalance |dE_melt + dE_mould + Q_out| of any
      /// step so far [J].
      double
      max_step_absolute_error() const
      {
        return max_step_abs_error;
      }

      /// Largest relative interface closure error of any step so far [-].
      double
      max_step_interface_error() const
      {
        return max_interface_error;
      }

      /// The last step's relative imbalance (record()) [-].
      double
      last_step_relative_error() const
      {
        return last_error;
      }

      /// The last step's absolute imbalance (record()) [J].
      double
      last_step_absolute_error() const
      {
        return last_abs_error;
      }

      /// The last step's interface closure |loss - deposited| [J].
      double
      last_step_interface_mismatch() const
      {
        return last_interface_mismatch;
      }

      /// Relative imbalance of the whole run so far [-].
      double
      run_relative_error() const;

      /// Change of the melt's energy since start() [J] (negative: lost).
      double
      melt_energy_change() const
      {
        return melt_total;
      }

      /// Change of the mould's stored energy since start() [J].
      double
      mould_energy_change() const
      {
        return mould_total;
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

      /// Store every total and extreme under @p prefix (ends in '/').
      void
      save_state(StateArchive &archive, const std::string &prefix) const;

      /// Restore what save_state() stored under @p prefix.
      void
      load_state(const StateArchive &archive, const std::string &prefix);

    private:
      double       melt_start = 0., mould_start = 0.;
      double       melt_total = 0., mould_total = 0.;
      double       total_outer_loss    = 0.;
      double       max_step_error      = 0.;
      double       max_step_abs_error  = 0.;
      double       max_interface_error = 0.;
      double       last_error = 0., last_abs_error = 0.;
      double       last_interface_mismatch = 0.;
      unsigned int steps                   = 0;
    };
  } // namespace coupling
} // namespace sphcast

#endif
