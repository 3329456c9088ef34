// Mould materials: the built-in library and the `Mould/Material N`
// subsections that define or override one.
#include "parameter_parsing.h"

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/patterns.h>
#include <sphcast/common/input_error.h>
#include <sphcast/common/list_parsing.h>
#include <sphcast/common/units.h>
#include <sphcast/fem/mould_material.h>

namespace sphcast
{
  namespace fem
  {
    namespace
    {
      MouldMaterial
      make_material(const std::string     &name,
                    const double           density,
                    const PiecewiseLinear &k,
                    const PiecewiseLinear &cp)
      {
        MouldMaterial m;
        m.name          = name;
        m.density       = density;
        m.conductivity  = k;
        m.specific_heat = cp;
        return m;
      }
    } // namespace



    std::map<std::string, MouldMaterial>
    mould_material_library()
    {
      std::map<std::string, MouldMaterial> lib;
      // docs/model.md, section "Materials": k = 0.65 - 2.5e-4 T,
      // c_p = 900 + 0.25 T (T in °C), exact as a two-point table over the
      // range they are meant for.
      const double T_0    = celsius_to_kelvin(0.);
      const double T_1500 = celsius_to_kelvin(1500.);
      lib["silica_sand"]  = make_material(
        "silica_sand",
        1600.,
        PiecewiseLinear({T_0, T_1500}, {0.65, 0.65 - 2.5e-4 * 1500.}),
        PiecewiseLinear({T_0, T_1500}, {900., 900. + 0.25 * 1500.}));
      // docs/model.md, section "Materials", gives k = 25-29 W/mK; the middle
      // of that range.
      lib["h13_steel"]   = make_material("h13_steel", 7800., 27., 460.);
      lib["copper"]      = make_material("copper", 8900., 390., 385.);
      lib["a356_solid"]  = make_material("a356_solid", 2680., 167., 963.);
      lib["a356_liquid"] = make_material("a356_liquid", 2400., 90., 1100.);
      lib["water"]       = make_material("water", 1000., 0.6, 4180.);
      return lib;
    }



    std::string
    mould_material_library_names()
    {
      std::string s;
      for (const auto &m : mould_material_library())
        s += (s.empty() ? "" : ", ") + m.first;
      return s;
    }



    void
    MouldMaterial::declare_parameters(dealii::ParameterHandler &prm)
    {
      using dealii::Patterns::Anything;
      prm.declare_entry("Name",
                        "",
                        Anything(),
                        "Name of a user material; a library name "
                        "overrides that library entry.");
      prm.declare_entry("Base",
                        "",
                        Anything(),
                        "Library material whose values fill the "
                        "entries left empty.");
      prm.declare_entry("Density",
                        "",
                        Anything(),
                        "Density [kg/m^3]; empty: the base material's.");
      prm.declare_entry("Thermal conductivity",
                        "",
                        Anything(),
                        "[W/(m K)], a number or `T[°C]: k, ...`.");
      prm.declare_entry("Specific heat",
                        "",
                        Anything(),
                        "[J/(kg K)], a number or `T[°C]: c_p, ...`.");
    }



    bool
    MouldMaterial::parse_parameters(
      dealii::ParameterHandler                   &prm,
      const std::string                          &file,
      const std::string                          &path,
      const std::map<std::string, MouldMaterial> &known)
    {
      using internal::parse_table;
      using list_parsing::trim;
      const std::string q    = path + "/";
      const std::string name = trim(prm.get("Name"));
      if (name.empty())
        return false;
      std::string base = trim(prm.get("Base"));
      if (base.empty() && known.count(name) > 0)
        base = name;
      MouldMaterial m;
      const bool    has_base = !base.empty();
      if (has_base)
        {
          if (known.count(base) == 0)
            throw InputError(file,
                             q + "Base",
                             "unknown material '" + base + "'",
                             mould_material_library_names());
          m = known.at(base);
        }
      m.name                = name;
      const std::string rho = trim(prm.get("Density"));
      const std::string k   = trim(prm.get("Thermal conductivity"));
      const std::string cp  = trim(prm.get("Specific heat"));
      if (!has_base && (rho.empty() || k.empty() || cp.empty()))
        throw InputError(file,
                         q + (rho.empty() ? "Density" :
                              k.empty()   ? "Thermal conductivity" :
                                            "Specific heat"),
                         "material '" + name +
                           "' is not in the library and needs every property",
                         "a value, or Base = a library material");
      if (!rho.empty())
        m.density =
          parse_table(
            file, q + "Density", rho, 0., 0., 0., true, "> 0 [kg/m^3]")
            .value(0.);
      // the tables are written in °C
      if (!k.empty())
        m.conductivity = parse_table(file,
                                     q + "Thermal conductivity",
                                     k,
                                     zero_celsius_in_kelvin,
                                     0.,
                                     0.,
                                     true,
                                     "> 0 [W/(m K)], or T[°C]: k, ...");
      if (!cp.empty())
        m.specific_heat = parse_table(file,
                                      q + "Specific heat",
                                      cp,
                                      zero_celsius_in_kelvin,
                                      0.,
                                      0.,
                                      true,
                                      "> 0 [J/(kg K)], or T[°C]: c_p, ...");
      if (!rho.empty() && rho.find(':') != std::string::npos)
        throw InputError(file,
                         q + "Density",
                         "must be a constant",
                         "> 0 [kg/m^3]");
      *this = m;
      return true;
    }
  } // namespace fem
} // namespace sphcast
