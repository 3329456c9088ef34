#include <sphcast/common/units.h>
#include <sphcast/sph/heat/melt_properties.h>
#include <stdexcept>

namespace sphcast
{
  namespace sph
  {
    namespace
    {
      constexpr double kelvin = zero_celsius_in_kelvin;
    }



    MeltProperties
    MeltProperties::from_library(const std::string &name)
    {
      MeltProperties m;
      m.name = name;
      if (name == "A356")
        {
          // Values and sources: docs/model.md, Materials. Between solidus
          // and liquidus the solid and liquid values are joined linearly in
          // T: the mixture a casting code uses when it has no measured
          // mushy-zone data.
          const double solidus  = 557. + kelvin;
          const double liquidus = 613. + kelvin;
          m.density             = 2400.;
          m.conductivity =
            ThermalPropertyTable({solidus, liquidus}, {167., 90.});
          m.specific_heat =
            ThermalPropertyTable({solidus, liquidus}, {963., 1100.});
          m.viscosity = ThermalPropertyTable(1.3e-3);
        }
      else if (name == "Water")
        {
          m.density       = 1000.;
          m.conductivity  = ThermalPropertyTable(0.6);
          m.specific_heat = ThermalPropertyTable(4180.);
          m.viscosity     = ThermalPropertyTable(1e-3);
        }
      else if (name == "CopperChill")
        {
          m.density       = 8900.;
          m.conductivity  = ThermalPropertyTable(390.);
          m.specific_heat = ThermalPropertyTable(385.);
        }
      else if (name == "H13")
        {
          // H13 data sheets give 25–29 W/mK between room temperature and
          // 400 °C (docs/model.md, Materials); the middle of the range.
          m.density       = 7800.;
          m.conductivity  = ThermalPropertyTable(27.);
          m.specific_heat = ThermalPropertyTable(460.);
        }
      else if (name == "SilicaSand")
        {
          // Linear in T, so two points give it exactly over 0–1500 °C.
          m.density       = 1600.;
          m.conductivity  = ThermalPropertyTable({kelvin, 1500. + kelvin},
                                                {0.65, 0.65 - 2.5e-4 * 1500.});
          m.specific_heat = ThermalPropertyTable({kelvin, 1500. + kelvin},
                                                 {900., 900. + 0.25 * 1500.});
        }
      else
        throw std::invalid_argument("unknown material '" + name + "'");
      return m;
    }



    std::vector<std::string>
    MeltProperties::library_names()
    {
      return {"A356", "Water", "CopperChill", "H13", "SilicaSand"};
    }
  } // namespace sph
} // namespace sphcast
