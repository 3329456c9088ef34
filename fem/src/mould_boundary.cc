// Boundary conditions of the mould: `Mould/Boundary N` and, stand-alone,
// the cavity's melt history `Mould/Cavity`.
#include "parameter_parsing.h"

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/patterns.h>
#include <sphcast/common/input_error.h>
#include <sphcast/common/list_parsing.h>
#include <sphcast/common/units.h>
#include <sphcast/fem/mould_boundary.h>

namespace sphcast
{
  namespace fem
  {
    std::string
    boundary_type_name(const BoundaryType type)
    {
      switch (type)
        {
          case BoundaryType::adiabatic:
            return "adiabatic";
          case BoundaryType::temperature:
            return "temperature";
          case BoundaryType::heat_flux:
            return "heat flux";
          case BoundaryType::convection:
            return "convection";
          case BoundaryType::radiation:
            return "radiation";
          case BoundaryType::cooling_channel:
            return "cooling channel";
          case BoundaryType::melt_contact:
            return "melt contact";
        }
      return "";
    }



    void
    MouldBoundary::declare_parameters(dealii::ParameterHandler &prm)
    {
      using dealii::Patterns::Anything;
      using dealii::Patterns::Double;
      using dealii::Patterns::Selection;
      prm.declare_entry("Name",
                        "",
                        Anything(),
                        "Comma-separated boundary names; empty: unused.");
      prm.declare_entry(
        "Type",
        "adiabatic",
        Selection("adiabatic|temperature|heat flux|convection|"
                  "radiation|cooling channel"),
        "temperature: T prescribed; heat flux: q into the mould; "
        "convection/cooling channel: h (T - T_inf), plus radiation when "
        "Emissivity > 0; radiation: eps sigma (T^4 - T_inf^4).");
      prm.declare_entry("Temperature",
                        "20",
                        Anything(),
                        "Prescribed/ambient/coolant temperature [°C], a "
                        "number or `t[s]: T[°C], ...`.");
      prm.declare_entry("Heat flux",
                        "0",
                        Anything(),
                        "Heat flux into the mould [W/m^2], a number or "
                        "`t[s]: q, ...`.");
      prm.declare_entry("Heat transfer coefficient",
                        "10",
                        Anything(),
                        "[W/(m^2 K)], a number or `t[s]: h, ...`.");
      prm.declare_entry("Emissivity", "0", Double(0., 1.), "[-]");
    }



    void
    MouldBoundary::parse_parameters(dealii::ParameterHandler &prm,
                                    const std::string        &file,
                                    const std::string        &path)
    {
      using internal::parse_table;
      const std::string q = path + "/";
      parameter_path      = path;
      names.clear();
      for (const auto &n : list_parsing::split(prm.get("Name"), ','))
        if (!n.empty())
          names.push_back(n);
      if (names.empty())
        return;

      const std::string name = prm.get("Type");
      for (const BoundaryType t : {BoundaryType::adiabatic,
                                   BoundaryType::temperature,
                                   BoundaryType::heat_flux,
                                   BoundaryType::convection,
                                   BoundaryType::radiation,
                                   BoundaryType::cooling_channel})
        if (boundary_type_name(t) == name)
          type = t;
      // temperatures are written in °C
      temperature = parse_table(file,
                                q + "Temperature",
                                prm.get("Temperature"),
                                0.,
                                zero_celsius_in_kelvin,
                                0.,
                                true,
                                "[°C] > -273.15, or t[s]: T[°C], ...");
      heat_flux   = parse_table(file,
                              q + "Heat flux",
                              prm.get("Heat flux"),
                              0.,
                              0.,
                              -1e300,
                              false,
                              "[W/m^2], or t[s]: q, ...");
      heat_transfer_coefficient =
        parse_table(file,
                    q + "Heat transfer coefficient",
                    prm.get("Heat transfer coefficient"),
                    0.,
                    0.,
                    0.,
                    false,
                    ">= 0 [W/(m^2 K)], or t[s]: h, ...");
      emissivity = prm.get_double("Emissivity");
      if (type == BoundaryType::radiation && !(emissivity > 0.))
        throw InputError(file,
                         q + "Emissivity",
                         "a radiation boundary needs an emissivity",
                         "0 < eps <= 1");
    }



    void
    MouldBoundary::declare_cavity_parameters(dealii::ParameterHandler &prm)
    {
      using dealii::Patterns::Anything;
      prm.declare_entry("Melt temperature",
                        "",
                        Anything(),
                        "Melt temperature history in the cavity [°C], a "
                        "number or `t[s]: T[°C], ...`; empty: adiabatic "
                        "cavity.");
      prm.declare_entry("Interfacial heat transfer coefficient",
                        "5000",
                        Anything(),
                        "IHTC between melt and mould [W/(m^2 K)], a "
                        "number or `t[s]: h, ...`.");
    }



    void
    MouldBoundary::parse_cavity_parameters(dealii::ParameterHandler &prm,
                                           const std::string        &file,
                                           const std::string        &path)
    {
      using internal::parse_table;
      parameter_path         = path;
      const std::string melt = list_parsing::trim(prm.get("Melt temperature"));
      if (melt.empty())
        return;
      type        = BoundaryType::melt_contact;
      temperature = parse_table(file,
                                path + "/Melt temperature",
                                melt,
                                0.,
                                zero_celsius_in_kelvin,
                                0.,
                                true,
                                "[°C], or t[s]: T[°C], ...");
      heat_transfer_coefficient =
        parse_table(file,
                    path + "/Interfacial heat transfer coefficient",
                    prm.get("Interfacial heat transfer coefficient"),
                    0.,
                    0.,
                    0.,
                    false,
                    ">= 0 [W/(m^2 K)], or t[s]: h, ...");
    }
  } // namespace fem
} // namespace sphcast
