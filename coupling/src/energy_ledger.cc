#include <algorithm>
#include <cmath>
#include <sphcast/coupling/energy_ledger.h>
#include <stdexcept>

namespace sphcast
{
  namespace coupling
  {
    namespace
    {
      /// Relative imbalance; scaled by the larger exchange, since either
      /// side alone may be nearly zero (a mould that only conducts outwards).
      double
      imbalance(const double d_melt,
                const double d_mould,
                const double q_out,
                const double exchanged = 0.)
      {
        const double scale = std::max({std::abs(d_melt),
                                       std::abs(d_mould),
                                       std::abs(q_out),
                                       std::abs(exchanged)});
        if (scale == 0.)
          return 0.;
        return std::abs(d_melt + d_mould + q_out) / scale;
      }
    } // namespace

    void
    EnergyLedger::start(const double melt_energy, const double mould_energy)
    {
      melt_start          = melt_energy;
      mould_start         = mould_energy;
      melt_total          = 0.;
      mould_total         = 0.;
      total_outer_loss    = 0.;
      max_step_error      = 0.;
      max_step_abs_error  = 0.;
      max_interface_error = 0.;
      steps               = 0;
    }

    double
    EnergyLedger::record(const double melt_change,
                         const double mould_change,
                         const double outer_heat_loss,
                         const double exchanged)
    {
      const double e =
        imbalance(melt_change, mould_change, outer_heat_loss, exchanged);
      melt_total += melt_change;
      mould_total += mould_change;
      total_outer_loss += outer_heat_loss;
      max_step_error =
        std::max(max_step_error, std::isfinite(e) ? e : INFINITY);
      const double a = std::abs(melt_change + mould_change + outer_heat_loss);
      max_step_abs_error =
        std::max(max_step_abs_error, std::isfinite(a) ? a : INFINITY);
      last_error     = e;
      last_abs_error = a;
      ++steps;
      return e;
    }

    double
    EnergyLedger::record_interface(const double melt_loss_to_mould,
                                   const double deposited,
                                   const double subtracted)
    {
      const double scale = std::max({std::abs(melt_loss_to_mould),
                                     std::abs(deposited),
                                     std::abs(subtracted)});
      const double e =
        scale > 0. ? std::abs(melt_loss_to_mould - deposited) / scale : 0.;
      max_interface_error =
        std::max(max_interface_error, std::isfinite(e) ? e : INFINITY);
      last_interface_mismatch = std::abs(melt_loss_to_mould - deposited);
      return e;
    }

    double
    EnergyLedger::run_relative_error() const
    {
      return imbalance(melt_total, mould_total, total_outer_loss);
    }

    void
    EnergyLedger::save_state(StateArchive      &archive,
                             const std::string &prefix) const
    {
      archive.put_reals(prefix + "values",
                        {melt_start,
                         mould_start,
                         melt_total,
                         mould_total,
                         total_outer_loss,
                         max_step_error,
                         max_step_abs_error,
                         max_interface_error,
                         last_error,
                         last_abs_error,
                         last_interface_mismatch});
      archive.put_integer(prefix + "steps", steps);
    }

    void
    EnergyLedger::load_state(const StateArchive &archive,
                             const std::string  &prefix)
    {
      const std::vector<double> &v = archive.reals(prefix + "values");
      if (v.size() != 11)
        throw std::runtime_error("the saved energy ledger is damaged");
      melt_start              = v[0];
      mould_start             = v[1];
      melt_total              = v[2];
      mould_total             = v[3];
      total_outer_loss        = v[4];
      max_step_error          = v[5];
      max_step_abs_error      = v[6];
      max_interface_error     = v[7];
      last_error              = v[8];
      last_abs_error          = v[9];
      last_interface_mismatch = v[10];
      steps = static_cast<unsigned int>(archive.integer(prefix + "steps"));
    }
  } // namespace coupling
} // namespace sphcast
