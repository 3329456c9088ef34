#include "coupling_parameters.h"

#include <sphcast/common/input_error.h>

#include <cmath>
#include <limits>
#include <sstream>

namespace sphcast
{
  void
  declare_coupling_parameters(dealii::ParameterHandler &prm)
  {
    using namespace dealii::Patterns;
    prm.enter_subsection("Mould");
    prm.declare_entry("Enabled",
                      "false",
                      Bool(),
                      "Whether the scene has an FEM mould coupled to the "
                      "melt (sphcast run). Its wall particles then stand for "
                      "the mould near the cavity and exchange heat with it.");
    prm.leave_subsection();

    prm.enter_subsection("Coupling");
    prm.declare_entry("Sub-steps",
                      "10",
                      Integer(1, 100000),
                      "SPH steps per mould (FEM) step K [-]: the heat that "
                      "crossed the interface during them is deposited on the "
                      "mould in one step.");
    prm.declare_entry(
      "Interfacial heat transfer coefficient",
      "inf",
      Anything(),
      "Melt-mould heat-transfer coefficient h [W/(m^2 K)] in series with "
      "both sides' conduction: 'inf' for perfect contact, a number, or a "
      "time table 't0:h0, t1:h1, ...' [s:W/(m^2 K)], linear in between "
      "(permanent mould ~5000, HPDC 1e4-1e5, sand 60-260).");
    prm.leave_subsection();
  }

  bool
  mould_enabled(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Mould");
    const bool on = prm.get_bool("Enabled");
    prm.leave_subsection();
    return on;
  }

  coupling::CouplingSettings
  parse_coupling_parameters(dealii::ParameterHandler &prm,
                            const std::string        &file)
  {
    coupling::CouplingSettings s;
    prm.enter_subsection("Coupling");
    s.sph_steps_per_coupling_step = prm.get_integer("Sub-steps");
    const std::string name = "Coupling/Interfacial heat transfer coefficient";
    const std::string text = prm.get("Interfacial heat transfer coefficient");
    prm.leave_subsection();

    const std::string allowed =
      "'inf', a number > 0, or 't0:h0, t1:h1, ...' with ascending t and h > 0";
    std::string trimmed;
    for (const char c : text)
      if (c != ' ' && c != '\t')
        trimmed += c;
    if (trimmed == "inf" || trimmed == "infinity")
      return s;
    std::istringstream entries(trimmed);
    std::string        entry;
    while (std::getline(entries, entry, ','))
      {
        const auto colon = entry.find(':');
        try
          {
            std::size_t used = 0;
            double      t = 0., h = 0.;
            if (colon == std::string::npos)
              {
                h = std::stod(entry, &used);
                if (used != entry.size() || !s.heat_transfer_coefficient.empty())
                  throw std::invalid_argument(entry);
              }
            else
              {
                t = std::stod(entry.substr(0, colon), &used);
                if (used != colon)
                  throw std::invalid_argument(entry);
                const std::string v = entry.substr(colon + 1);
                h                   = std::stod(v, &used);
                if (used != v.size())
                  throw std::invalid_argument(entry);
              }
            if (!(h > 0.) || !std::isfinite(h))
              throw InputError(file, name, "h = " + entry + " is not > 0", allowed);
            if (!s.heat_transfer_coefficient.empty() &&
                !(t > s.heat_transfer_coefficient.back().first))
              throw InputError(file, name, "times must ascend", allowed);
            s.heat_transfer_coefficient.emplace_back(t, h);
          }
        catch (const std::invalid_argument &)
          {
            throw InputError(file, name, "'" + text + "' cannot be read", allowed);
          }
        catch (const std::out_of_range &)
          {
            throw InputError(file, name, "'" + text + "' is out of range", allowed);
          }
      }
    if (s.heat_transfer_coefficient.empty())
      throw InputError(file, name, "is empty", allowed);
    return s;
  }
} // namespace sphcast
