#ifndef sphcast_apps_heat_parameters_h
#define sphcast_apps_heat_parameters_h

#include <sphcast/sph/heat/heat_settings.h>
#include <string>

namespace dealii
{
  class ParameterHandler;
}

namespace sphcast
{
  /**
   * Declare `subsection Heat` (with `subsection Thermal wall`) and
   * `subsection Solidification`: switches, initial melt temperature [°C],
   * melt material and its k/c_p/mu tables [°C : SI], thermal wall type,
   * temperature [°C] and heat-transfer coefficient [W/(m^2 K)], solidus and
   * liquidus [°C], latent heat [J/kg], solid fraction model, coherency,
   * mushy viscosity, end of feeding. Every parameter carries its unit and a
   * Patterns range.
   */
  void
  declare_heat_parameters(dealii::ParameterHandler &prm);

  /**
   * Read and check what declare_heat_parameters() declared, converting
   * °C to K. Throws sphcast::InputError(@p file, parameter, message,
   * allowed) for contradictory or malformed settings: a solidus above the
   * liquidus, a solvent melting point not above an alloy's liquidus, a
   * malformed or non-positive property table, solidification without heat.
   */
  sph::HeatSettings
  parse_heat_parameters(dealii::ParameterHandler &prm, const std::string &file);

  /**
   * Parse a property table `T1:v1, T2:v2, ...` (T in °C, non-decreasing,
   * values > 0) into a table in K. Throws InputError(@p file,
   * @p parameter, ...) when malformed. Empty text gives an invalid table.
   */
  sph::ThermalPropertyTable
  parse_property_table(const std::string &text,
                       const std::string &file,
                       const std::string &parameter);
} // namespace sphcast

#endif
