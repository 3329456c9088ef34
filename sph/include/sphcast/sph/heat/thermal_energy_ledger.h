#ifndef sphcast_sph_thermal_energy_ledger_h
#define sphcast_sph_thermal_energy_ledger_h

#include <algorithm>
#include <cmath>

namespace sphcast
{
  namespace sph
  {
    /**
     * Energy bookkeeping of the SPH thermal problem [J] (J/m in 2D).
     *
     * content is `sum m H` over every particle whose enthalpy evolves (melt,
     * frozen melt, conducting walls), H measured from 0 °C. Heat that left
     * through fixed-temperature and heat-transfer-coefficient walls is
     * counted positive. With everything accounted for, imbalance() is zero
     * to round-off: the pairwise conduction sum is antisymmetric to the
     * last bit, so any imbalance beyond round-off is a bug.
     */
    struct ThermalEnergyLedger
    {
      /// sum m H when the solver was initialised [J].
      double initial_content = 0.;
      /// sum m H now [J].
      double content = 0.;
      /// Heat that left through fixed-temperature and heat-transfer-
      /// coefficient walls [J].
      double heat_to_walls = 0.;
      /// Enthalpy brought in by particles added after initialisation
      /// (inflow), minus that taken out by removed ones [J].
      double net_inflow = 0.;
      /// Kinetic energy of particles stopped at the coherency fraction [J];
      /// a flow quantity, kept out of imbalance().
      double kinetic_energy_removed_at_freezing = 0.;

      /// `content - initial - inflow + heat out` [J]: zero to round-off.
      double
      imbalance() const
      {
        return (content - initial_content) - net_inflow + heat_to_walls;
      }

      /// imbalance() relative to the largest magnitude involved [-].
      double
      relative_imbalance() const
      {
        const double scale = std::max({std::abs(initial_content),
                                       std::abs(content),
                                       std::abs(heat_to_walls),
                                       std::abs(net_inflow),
                                       1e-300});
        return imbalance() / scale;
      }
    };
  } // namespace sph
} // namespace sphcast

#endif
