#include "heat_parameters.h"

#include <cmath>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/patterns.h>
#include <sphcast/common/input_error.h>
#include <sphcast/common/units.h>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace sphcast
{
  namespace
  {
    constexpr double kelvin = zero_celsius_in_kelvin;

    std::string
    material_selection()
    {
      std::string names;
      for (const auto &n : sph::MeltProperties::library_names())
        names += (names.empty() ? "" : "|") + n;
      return names;
    }

    std::string
    format_celsius(const double T)
    {
      std::ostringstream s;
      s << T - kelvin << " °C";
      return s.str();
    }
  } // namespace



  void
  declare_heat_parameters(dealii::ParameterHandler &prm)
  {
    using dealii::Patterns::Anything;
    using dealii::Patterns::Bool;
    using dealii::Patterns::Double;
    using dealii::Patterns::Selection;

    prm.enter_subsection("Heat");
    prm.declare_entry("Enabled",
                      "false",
                      Bool(),
                      "Solve the enthalpy equation of the melt (SPH "
                      "conduction, Cleary & Monaghan 1999).");
    prm.declare_entry("Initial melt temperature",
                      "700",
                      Double(-zero_celsius_in_kelvin),
                      "Temperature of the melt at the start and of poured "
                      "particles [°C].");
    prm.declare_entry(
      "Melt material",
      "A356",
      Selection(material_selection()),
      "Melt properties from the library (docs/model.md, Materials); "
      "the tables below override single properties.");
    prm.declare_entry("Conductivity table",
                      "",
                      Anything(),
                      "Thermal conductivity k(T) as 'T:k, T:k, ...' with T "
                      "[°C] non-decreasing and k [W/(m K)] > 0, piecewise "
                      "linear, constant beyond the ends; empty: the "
                      "material's.");
    prm.declare_entry("Specific heat table",
                      "",
                      Anything(),
                      "Specific heat c_p(T) as 'T:c, ...', T [°C], c_p "
                      "[J/(kg K)] > 0, sensible part only; empty: the "
                      "material's.");
    prm.declare_entry("Viscosity table",
                      "",
                      Anything(),
                      "Liquid viscosity mu(T) as 'T:mu, ...', T [°C], mu "
                      "[Pa s] > 0; empty: the material's.");
    prm.declare_entry("Time step factor",
                      "0.1",
                      Double(1e-6, 0.5),
                      "C in the thermal step limit dt <= C h^2/alpha [-] "
                      "(explicit conduction is unstable above about 0.17).");
    prm.declare_entry("Evaluation displacement",
                      "0.1",
                      Double(0., 1.),
                      "While the melt flows: the conduction rates are "
                      "evaluated again once the fastest melt particle may "
                      "have moved this share of h since their last "
                      "evaluation (or the explicit step limit has passed), "
                      "and held over the flow steps in between, as one "
                      "explicit step [-]; 0: evaluated every flow step "
                      "(the flow's acoustic step is some hundred times "
                      "below the heat's).");
    prm.declare_entry("Integration at rest",
                      "Auto",
                      Selection("Auto|Implicit|Explicit"),
                      "Time integration of the enthalpy while the melt rests "
                      "(past Flow/End time, or without flow): Implicit, "
                      "backward Euler at a step chosen by its error "
                      "estimate (energy conserved to round-off); Explicit, "
                      "Euler at the step limit C h^2/alpha; Auto, implicit "
                      "once a flowing melt has come to rest, explicit in a "
                      "scene without flow.");
    prm.declare_entry("Implicit tolerance",
                      "7.5e-4",
                      Double(1e-7, 0.1),
                      "Implicit integration: local error allowed per step, "
                      "a particle's enthalpy error over its c_p as a share "
                      "of the scene's temperature span at the first "
                      "implicit step [-].");
    prm.enter_subsection("Thermal wall");
    prm.declare_entry("Type",
                      "FixedTemperature",
                      Selection("FixedTemperature|Adiabatic|"
                                "HeatTransferCoefficient|Conducting"),
                      "Wall particles held at the wall temperature; "
                      "adiabatic; at the wall temperature behind an "
                      "interfacial heat-transfer coefficient; or conducting "
                      "with their own enthalpy (a chill or mould of the wall "
                      "material).");
    prm.declare_entry("Temperature",
                      "200",
                      Double(-zero_celsius_in_kelvin),
                      "Wall temperature (initial temperature of a "
                      "conducting wall) [°C].");
    prm.declare_entry("Heat transfer coefficient",
                      "5000",
                      Double(0.),
                      "Interfacial heat-transfer coefficient h [W/(m^2 K)] "
                      "(Al in resin sand 60-260, permanent mould ~5000, "
                      "HPDC 1e4-1e5).");
    prm.declare_entry("Material",
                      "H13",
                      Selection(material_selection()),
                      "Material of a conducting wall.");
    prm.leave_subsection();
    prm.leave_subsection();

    prm.enter_subsection("Solidification");
    prm.declare_entry("Enabled",
                      "false",
                      Bool(),
                      "Track solid fraction and release latent heat between "
                      "solidus and liquidus (needs Heat/Enabled).");
    prm.declare_entry("Solidus temperature",
                      "557",
                      Double(-zero_celsius_in_kelvin),
                      "Solidus T_s [°C]; equal to the liquidus for a pure "
                      "metal.");
    prm.declare_entry("Liquidus temperature",
                      "613",
                      Double(-zero_celsius_in_kelvin),
                      "Liquidus T_l [°C].");
    prm.declare_entry("Latent heat",
                      "3.89e5",
                      Double(0.),
                      "Latent heat of fusion L [J/kg].");
    prm.declare_entry("Solid fraction model",
                      "LeverRule",
                      Selection("LeverRule|Scheil"),
                      "Equilibrium lever rule, or Scheil (1942) with the "
                      "remaining liquid freezing as eutectic at the "
                      "solidus, both on the linear phase diagram through "
                      "the solvent melting point, liquidus and solidus.");
    prm.declare_entry("Solvent melting temperature",
                      "660.3",
                      Double(-zero_celsius_in_kelvin),
                      "Melting point of the pure solvent T_m [°C] (Al: "
                      "660.3); partition coefficient k = (T_m - T_l)/(T_m - "
                      "T_s).");
    prm.declare_entry("Coherency fraction",
                      "0.6",
                      Double(0., 1.),
                      "Solid fraction at which melt particles become frozen "
                      "(stop moving, keep conducting) [-].");
    prm.declare_entry("Freeze at coherency",
                      "true",
                      Bool(),
                      "Whether particles freeze at the coherency fraction.");
    prm.declare_entry("Mushy viscosity model",
                      "KriegerDougherty1959",
                      Selection("KriegerDougherty1959|None"),
                      "Viscosity rise with solid fraction: Krieger & "
                      "Dougherty (1959) mu_l (1 - f_s/f_max)^(-[eta] f_max), "
                      "or the liquid value.");
    prm.declare_entry("Maximum packing fraction",
                      "0.64",
                      Double(1e-3, 1.),
                      "f_max of Krieger-Dougherty [-].");
    prm.declare_entry("Intrinsic viscosity",
                      "2.5",
                      Double(0.),
                      "[eta] of Krieger-Dougherty [-] (2.5: spheres).");
    prm.declare_entry("Maximum viscosity ratio",
                      "1e4",
                      Double(1.),
                      "Cap of mu/mu_liquid in the mushy zone [-].");
    prm.declare_entry("Feeding end temperature fraction",
                      "0.1",
                      Double(0., 1.),
                      "End of feeding at T_s + fraction (T_l - T_s), where "
                      "cooling rate, gradient and Niyama are recorded [-] "
                      "(Carlson & Beckermann 2009: 0.1).");
    prm.leave_subsection();
  }



  sph::ThermalPropertyTable
  parse_property_table(const std::string &text,
                       const std::string &file,
                       const std::string &parameter)
  {
    const std::string allowed =
      "'T:value, T:value, ...' with T in °C non-decreasing and values > 0, "
      "e.g. '557:167, 613:90'";
    std::vector<double> T, v;
    std::stringstream   items(text);
    std::string         item;
    while (std::getline(items, item, ','))
      {
        if (item.find_first_not_of(" \t") == std::string::npos)
          {
            if (text.find_first_not_of(" \t,") == std::string::npos)
              break;
            throw InputError(file,
                             parameter,
                             "empty entry in the table",
                             allowed);
          }
        const auto colon = item.find(':');
        if (colon == std::string::npos)
          throw InputError(file,
                           parameter,
                           "entry '" + item + "' lacks ':'",
                           allowed);
        try
          {
            std::size_t       used_t = 0, used_v = 0;
            const std::string ts = item.substr(0, colon),
                              vs = item.substr(colon + 1);
            const double t       = std::stod(ts, &used_t);
            const double value   = std::stod(vs, &used_v);
            if (ts.find_first_not_of(" \t", used_t) != std::string::npos ||
                vs.find_first_not_of(" \t", used_v) != std::string::npos)
              throw std::invalid_argument("trailing text");
            T.push_back(t + kelvin);
            v.push_back(value);
          }
        catch (const std::logic_error &)
          {
            throw InputError(file,
                             parameter,
                             "entry '" + item + "' is not 'number:number'",
                             allowed);
          }
        if (!(v.back() > 0.) || !std::isfinite(v.back()))
          throw InputError(file,
                           parameter,
                           "value in '" + item + "' must be positive",
                           allowed);
        if (!(T.back() > 0.))
          throw InputError(file,
                           parameter,
                           "temperature in '" + item +
                             "' is below absolute zero",
                           allowed);
      }
    if (T.empty())
      return {};
    try
      {
        return sph::ThermalPropertyTable(T, v);
      }
    catch (const std::invalid_argument &e)
      {
        throw InputError(file, parameter, e.what(), allowed);
      }
  }



  sph::HeatSettings
  parse_heat_parameters(dealii::ParameterHandler &prm, const std::string &file)
  {
    sph::HeatSettings s;
    prm.enter_subsection("Heat");
    s.enabled             = prm.get_bool("Enabled");
    s.initial_temperature = prm.get_double("Initial melt temperature") + kelvin;
    s.melt        = sph::MeltProperties::from_library(prm.get("Melt material"));
    const auto k  = parse_property_table(prm.get("Conductivity table"),
                                        file,
                                        "Heat/Conductivity table");
    const auto cp = parse_property_table(prm.get("Specific heat table"),
                                         file,
                                         "Heat/Specific heat table");
    const auto mu = parse_property_table(prm.get("Viscosity table"),
                                         file,
                                         "Heat/Viscosity table");
    if (k.valid())
      s.melt.conductivity = k;
    if (cp.valid())
      s.melt.specific_heat = cp;
    if (mu.valid())
      s.melt.viscosity = mu;
    s.time_step_factor            = prm.get_double("Time step factor");
    const std::string integration = prm.get("Integration at rest");
    s.integration_at_rest =
      integration == "Explicit" ? sph::ThermalIntegration::explicit_euler :
      integration == "Implicit" ? sph::ThermalIntegration::implicit_euler :
                                  sph::ThermalIntegration::automatic;
    s.implicit_tolerance      = prm.get_double("Implicit tolerance");
    s.evaluation_displacement = prm.get_double("Evaluation displacement");
    prm.enter_subsection("Thermal wall");
    const std::string type = prm.get("Type");
    s.wall.type =
      type == "Adiabatic" ? sph::ThermalWallType::adiabatic :
      type == "HeatTransferCoefficient" ?
                            sph::ThermalWallType::heat_transfer_coefficient :
      type == "Conducting" ? sph::ThermalWallType::conducting :
                             sph::ThermalWallType::fixed_temperature;
    s.wall.temperature = prm.get_double("Temperature") + kelvin;
    s.wall.heat_transfer_coefficient =
      prm.get_double("Heat transfer coefficient");
    s.wall.material = sph::MeltProperties::from_library(prm.get("Material"));
    prm.leave_subsection();
    prm.leave_subsection();
    if (s.wall.type == sph::ThermalWallType::heat_transfer_coefficient &&
        !(s.wall.heat_transfer_coefficient > 0.))
      throw InputError(file,
                       "Heat/Thermal wall/Heat transfer coefficient",
                       "must be positive for a HeatTransferCoefficient wall",
                       "> 0 W/(m^2 K)");

    auto &sol = s.solidification;
    prm.enter_subsection("Solidification");
    sol.enabled              = prm.get_bool("Enabled");
    sol.solidus_temperature  = prm.get_double("Solidus temperature") + kelvin;
    sol.liquidus_temperature = prm.get_double("Liquidus temperature") + kelvin;
    sol.latent_heat          = prm.get_double("Latent heat");
    sol.model                = prm.get("Solid fraction model") == "Scheil" ?
                                 sph::SolidFractionModel::scheil :
                                 sph::SolidFractionModel::lever_rule;
    sol.solvent_melting_temperature =
      prm.get_double("Solvent melting temperature") + kelvin;
    sol.coherency_fraction       = prm.get_double("Coherency fraction");
    sol.freeze_at_coherency      = prm.get_bool("Freeze at coherency");
    sol.viscosity_model          = prm.get("Mushy viscosity model") == "None" ?
                                     sph::MushyViscosityModel::none :
                                     sph::MushyViscosityModel::krieger_dougherty1959;
    sol.maximum_packing_fraction = prm.get_double("Maximum packing fraction");
    sol.intrinsic_viscosity      = prm.get_double("Intrinsic viscosity");
    sol.maximum_viscosity_ratio  = prm.get_double("Maximum viscosity ratio");
    sol.feeding_end_temperature_fraction =
      prm.get_double("Feeding end temperature fraction");
    prm.leave_subsection();

    if (sol.enabled)
      {
        if (!s.enabled)
          throw InputError(file,
                           "Solidification/Enabled",
                           "solidification needs the enthalpy equation",
                           "false, or set Heat/Enabled = true");
        if (sol.solidus_temperature > sol.liquidus_temperature)
          throw InputError(file,
                           "Solidification/Solidus temperature",
                           "must not exceed the liquidus (" +
                             format_celsius(sol.liquidus_temperature) + ")",
                           "<= liquidus");
        if (sol.solidus_temperature < sol.liquidus_temperature &&
            !(sol.solvent_melting_temperature > sol.liquidus_temperature))
          throw InputError(file,
                           "Solidification/Solvent melting temperature",
                           "must lie above the liquidus (" +
                             format_celsius(sol.liquidus_temperature) +
                             ") of an alloy",
                           "> liquidus");
      }
    return s;
  }
} // namespace sphcast
