#include "coupling_parameters.h"

#include <cmath>
#include <limits>
#include <sphcast/common/input_error.h>
#include <sphcast/common/list_parsing.h>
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
    prm.declare_entry(
      "Sub-steps",
      "auto",
      Anything(),
      "SPH steps per mould (FEM) step K [-]: the heat that crossed the "
      "interface during them is deposited on the mould in one step. 'auto': "
      "chosen step by step from the estimated error of the cavity-wall "
      "temperatures (Interface tolerance) and the stiffness of the "
      "melt-mould loop (docs/model.md, Sub-stepping); a number 1-100000 "
      "fixes K.");
    prm.declare_entry("Maximum sub-steps",
                      "0",
                      Integer(0, 100000),
                      "With Sub-steps = auto: a bound on the K chosen [-] "
                      "(0: none, the default; the error estimate, the "
                      "loop's stiffness and the redo of a step far off its "
                      "tolerance choose K, docs/model.md, Sub-stepping).");
    prm.declare_entry(
      "Interface tolerance",
      "0.005",
      Double(0.),
      "With Sub-steps = auto: local error allowed per coupling step in the "
      "cavity-wall temperatures, as a share of the melt-mould temperature "
      "difference (melt's initial temperature less the coldest cavity wall "
      "at the start) [-] (docs/model.md, Sub-stepping).");
    prm.declare_entry(
      "Maximum coupling step",
      "0",
      Double(0.),
      "A coupling step also ends once it has lasted this long [s] (0: no "
      "limit). With Sub-steps = auto the error control sets the step; with "
      "a fixed K the staggered scheme holds the mould temperature the melt "
      "sees for a whole step, so keep it short against the interface's "
      "response (sand behind h = 500 W/m^2K: ~3 s), in particular once the "
      "melt rests and the SPH step is the heat's.");
    prm.declare_entry(
      "Interfacial heat transfer coefficient",
      "inf",
      Anything(),
      "Melt-mould heat-transfer coefficient h [W/(m^2 K)] in series with "
      "both sides' conduction: 'inf' for perfect contact, a number, or a "
      "time table 't0:h0, t1:h1, ...' [s:W/(m^2 K)], linear in between "
      "(permanent mould ~5000, HPDC 1e4-1e5, sand 60-260).");
    prm.declare_entry(
      "Scheme",
      "Auto",
      Selection("Auto|Explicit|Implicit"),
      "Auto: staggered while the interface is not stiff (the mould closes "
      "less than the melt-mould temperature difference in one coupling "
      "step), implicit where it is (falls back to Explicit with adaptive "
      "mould refinement). Explicit: staggered, the melt sees the mould temperatures of the "
      "start of each coupling step (one pass; stable while the coupling step "
      "is short against the interface time scale, docs/verification.md). "
      "Implicit: fixed-point iterations with Aitken relaxation until the "
      "melt sees the mould temperatures of the end of the step (stiff "
      "interfaces: chills, h >= 1e4); each iteration redoes the step's K SPH "
      "sub-steps (flow, inflow, outflow included) and its FEM step from an "
      "in-memory snapshot; needs a mould without adaptive refinement.");
    prm.declare_entry("Relaxation",
                      "0.5",
                      Double(0., 1.),
                      "Implicit: relaxation factor of the first fixed-point "
                      "iteration of each step (0, 1] [-]; Aitken adapts it "
                      "after that.");
    prm.declare_entry("Max iterations",
                      "30",
                      Integer(1, 1000),
                      "Implicit: fixed-point iterations per coupling step at "
                      "most [-].");
    prm.declare_entry("Tolerance",
                      "0.001",
                      Double(0.),
                      "Implicit: stop when the mould temperatures seen by the "
                      "melt change by less than this [K].");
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
    const std::string sub_steps = list_parsing::trim(prm.get("Sub-steps"));
    if (sub_steps == "auto")
      s.sph_steps_per_coupling_step = 0;
    else
      {
        double K = 0.;
        try
          {
            K = list_parsing::to_number(sub_steps);
          }
        catch (const std::invalid_argument &)
          {
            K = 0.;
          }
        if (!(K >= 1.) || !(K <= 100000.) || K != std::floor(K))
          {
            prm.leave_subsection();
            throw InputError(file,
                             "Coupling/Sub-steps",
                             "'" + sub_steps + "' is neither auto nor a K",
                             "auto, or an integer 1-100000");
          }
        s.sph_steps_per_coupling_step = static_cast<unsigned int>(K);
      }
    s.max_sph_steps_per_coupling_step = prm.get_integer("Maximum sub-steps");
    s.interface_tolerance             = prm.get_double("Interface tolerance");
    s.max_coupling_step               = prm.get_double("Maximum coupling step");
    const std::string scheme          = prm.get("Scheme");
    s.scheme =
      scheme == "Implicit" ?
        coupling::CouplingScheme::implicit_fixed_point :
        (scheme == "Explicit" ? coupling::CouplingScheme::explicit_staggered :
                                coupling::CouplingScheme::automatic);
    if (!(s.interface_tolerance > 0.))
      {
        prm.leave_subsection();
        throw InputError(file,
                         "Coupling/Interface tolerance",
                         "must be > 0",
                         "a share of the temperature difference > 0 [-]");
      }
    s.relaxation     = prm.get_double("Relaxation");
    s.max_iterations = prm.get_integer("Max iterations");
    s.tolerance      = prm.get_double("Tolerance");
    if (!(s.relaxation > 0.))
      {
        prm.leave_subsection();
        throw InputError(file,
                         "Coupling/Relaxation",
                         "must be > 0 (0 would never move)",
                         "a number in (0, 1]");
      }
    if (!(s.tolerance > 0.))
      {
        prm.leave_subsection();
        throw InputError(file,
                         "Coupling/Tolerance",
                         "must be > 0",
                         "a temperature change > 0 [K]");
      }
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
                if (used != entry.size() ||
                    !s.heat_transfer_coefficient.empty())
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
              throw InputError(file,
                               name,
                               "h = " + entry + " is not > 0",
                               allowed);
            if (!s.heat_transfer_coefficient.empty() &&
                !(t > s.heat_transfer_coefficient.back().first))
              throw InputError(file, name, "times must ascend", allowed);
            s.heat_transfer_coefficient.emplace_back(t, h);
          }
        catch (const std::invalid_argument &)
          {
            throw InputError(file,
                             name,
                             "'" + text + "' cannot be read",
                             allowed);
          }
        catch (const std::out_of_range &)
          {
            throw InputError(file,
                             name,
                             "'" + text + "' is out of range",
                             allowed);
          }
      }
    if (s.heat_transfer_coefficient.empty())
      throw InputError(file, name, "is empty", allowed);
    return s;
  }

  void
  check_coupling_settings(const coupling::CouplingSettings &coupling,
                          const sph::SceneSettings         &scene,
                          const fem::MouldSettings         &mould,
                          const std::string                &file)
  {
    if (coupling.scheme != coupling::CouplingScheme::implicit_fixed_point)
      return;
    (void)scene;
    if (mould.adaptive_refinement)
      throw InputError(file,
                       "Coupling/Scheme",
                       "Implicit goes back to a snapshot of the mould's "
                       "temperatures every iteration, which holds no mesh; "
                       "adaptive refinement changes the mesh",
                       "Coupling/Scheme = Explicit, or "
                       "Mould/Refinement/Adaptive = false");
  }
} // namespace sphcast
