#ifndef sphcast_sph_melt_properties_h
#define sphcast_sph_melt_properties_h

#include <sphcast/sph/heat/thermal_property_table.h>
#include <string>
#include <vector>

namespace sphcast
{
  namespace sph
  {
    /**
     * Thermophysical properties of one SPH material: the melt, or a
     * conducting wall material such as a copper chill. Temperatures in the
     * tables are in K, everything SI.
     *
     * Solidification shrinkage is not modelled: the SPH rest density is one
     * number per material (for an alloy, the liquid value), so that mass and
     * volume of a particle do not change when it freezes.
     */
    struct MeltProperties
    {
      /// Name as used in input files (A356, Water, CopperChill, ...).
      std::string name;
      /// Rest density [kg/m^3].
      double density = 0.;
      /// Thermal conductivity k(T) [W/(m K)].
      ThermalPropertyTable conductivity;
      /// Specific heat capacity c_p(T) [J/(kg K)] (sensible part only; the
      /// latent heat is added by the solidification model).
      ThermalPropertyTable specific_heat;
      /// Dynamic viscosity of the liquid mu(T) [Pa s]; empty for materials
      /// that never flow.
      ThermalPropertyTable viscosity;

      /**
       * The library of docs/model.md (Materials), by @p name: `A356`
       * (Al-7Si-0.3Mg: solid 167 W/mK, 963 J/kgK below the solidus 557 °C,
       * liquid 90 W/mK, 1100 J/kgK above the liquidus 613 °C, linear in
       * between, mu = 1.3e-3 Pa s, density of the liquid 2400 kg/m^3), `Water`
       * (0.6 W/mK, 4180 J/kgK, 1e-3 Pa s, 1000 kg/m^3), `CopperChill`
       * (390 W/mK, 385 J/kgK, 8900 kg/m^3), `H13` (27 W/mK, 460 J/kgK,
       * 7800 kg/m^3) and `SilicaSand` (k = 0.65 - 2.5e-4 T[°C],
       * c_p = 900 + 0.25 T[°C], 1600 kg/m^3, tabulated 0–1500 °C). Throws
       * std::invalid_argument for an unknown name.
       */
      static MeltProperties
      from_library(const std::string &name);

      /// The names from_library() knows.
      static std::vector<std::string>
      library_names();
    };
  } // namespace sph
} // namespace sphcast

#endif
