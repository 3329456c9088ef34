#include "case_input.h"

#include "coupling_parameters.h"
#include "heat_parameters.h"
#include "sph_parameters.h"

#include <deal.II/base/exceptions.h>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sphcast/common/input_error.h>
#include <sphcast/fem/mould_settings.h>
#include <sstream>


namespace sphcast
{
  namespace
  {
    /// deal.II's exception text without its banner, on one line.
    std::string
    plain_message(const dealii::ExceptionBase &e)
    {
      std::ostringstream info;
      e.print_info(info);
      std::string        s, word;
      std::istringstream words(info.str());
      while (words >> word)
        s += (s.empty() ? "" : " ") + word;
      return s;
    }

    /**
     * Read a JSON case (deal.II's layout: nested objects per subsection,
     * each entry a string or {"value": string}) entry by entry, so that a
     * rejected value names its parameter.
     */
    void
    read_json(dealii::ParameterHandler &prm, const std::string &file)
    {
      nlohmann::json tree;
      try
        {
          std::ifstream in(file);
          tree = nlohmann::json::parse(in);
        }
      catch (const std::exception &e)
        {
          throw InputError(file,
                           "",
                           "is not valid JSON: " + std::string(e.what()));
        }
      std::function<void(const nlohmann::json &, const std::string &)> walk =
        [&](const nlohmann::json &node, const std::string &path) {
          for (auto it = node.begin(); it != node.end(); ++it)
            {
              const std::string name =
                path.empty() ? it.key() : path + "/" + it.key();
              std::string value;
              if (it->is_object() && it->contains("value"))
                value = (*it)["value"].is_string() ?
                          (*it)["value"].get<std::string>() :
                          (*it)["value"].dump();
              else if (it->is_object())
                {
                  prm.enter_subsection(it.key());
                  walk(*it, name);
                  prm.leave_subsection();
                  continue;
                }
              else
                value = it->is_string() ? it->get<std::string>() : it->dump();
              try
                {
                  prm.set(it.key(), value);
                }
              catch (const dealii::ExceptionBase &e)
                {
                  throw InputError(file, name, plain_message(e));
                }
            }
        };
      walk(tree, "");
    }

    bool
    ends_with(const std::string &s, const std::string &suffix)
    {
      return s.size() >= suffix.size() &&
             s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
    }
  } // namespace

  void
  declare_case_parameters(dealii::ParameterHandler &prm, const CaseKind kind)
  {
    using dealii::Patterns::Anything;
    using dealii::Patterns::Double;
    using dealii::Patterns::Integer;
    prm.declare_entry("Dimension",
                      "2",
                      Integer(2, 3),
                      "Space dimension of the scene [-]: 2 for a planar "
                      "scene (per metre of depth), 3 otherwise.");
    prm.declare_entry("Case name",
                      "case",
                      Anything(),
                      "Name of the case, used in summary.json and as the "
                      "default output directory results/<Case name>.");

    prm.enter_subsection("Time");
    prm.declare_entry("End time",
                      "1.0",
                      Double(0.),
                      "Simulated time at which the run stops [s].");
    prm.declare_entry("Time step",
                      "0.01",
                      Double(0.),
                      kind == CaseKind::mould ?
                        "Time step of the mould solver [s] (the largest "
                        "step, for adaptive schemes)." :
                        "Largest time step [s]: SPH steps are adaptive "
                        "below it; the mould and the coupling advance by "
                        "this step.");
    if (kind == CaseKind::run)
      prm.declare_entry("Stop when solid",
                        "false",
                        dealii::Patterns::Bool(),
                        "Stop the run, before End time, once every melt "
                        "particle has solidified (solid fraction 1): a "
                        "casting's run ends when it is solid.");
    prm.leave_subsection();

    prm.enter_subsection("Output");
    prm.declare_entry("Directory",
                      "",
                      Anything(),
                      "Output directory; empty means results/<Case name>. "
                      "The command-line option --output overrides it.");
    prm.declare_entry("Interval",
                      "0.05",
                      Double(0.),
                      "Simulated time between two field outputs for "
                      "ParaView [s]; 0 writes only the first and last.");
    prm.declare_entry("Probe interval",
                      "0.0",
                      Double(0.),
                      "Simulated time between two rows of the probe and "
                      "ledger CSV series [s]; 0 writes every step.");
    prm.leave_subsection();

    if (kind == CaseKind::run)
      {
        prm.enter_subsection("Output");
        prm.declare_entry(
          "Interval at rest",
          "0.0",
          Double(0.),
          "Simulated time between two field outputs once the melt is at "
          "rest (after Flow/End time) [s]: solidification takes minutes "
          "where the fill took seconds; 0: the same as Interval.");
        prm.declare_entry(
          "Checkpoint interval",
          "0.0",
          Double(0.),
          "Simulated time between two checkpoints [s] (OUTPUT/checkpoint/"
          "checkpoint.h5, HDF5, replaced atomically, so the last good one "
          "survives a kill); 0: none on this count. A completed run always "
          "writes a final one. `sphcast run CASE --restart OUTPUT` "
          "continues from it.");
        prm.declare_entry("Checkpoint step interval",
                          "0",
                          Integer(0),
                          "Steps between two checkpoints [-] (coupling steps "
                          "with a mould, SPH steps otherwise); 0: none on "
                          "this count.");
        prm.declare_entry("Checkpoint wall-clock interval",
                          "0.0",
                          Double(0.),
                          "Wall-clock time between two checkpoints [s]; 0: "
                          "none on this count. Useful for long runs on "
                          "machines that may stop; a checkpoint taken on "
                          "this count continues as bitwise as any other.");
        prm.leave_subsection();
        declare_sph_parameters(prm);
        declare_heat_parameters(prm);
        declare_coupling_parameters(prm);
      }
    fem::declare_mould_parameters(prm, kind == CaseKind::mould);
  }

  void
  read_case_file(dealii::ParameterHandler &prm,
                 const std::string        &file,
                 const CommandLine        &command_line)
  {
    {
      std::ifstream probe(file);
      if (!probe)
        throw InputError(file,
                         "",
                         "cannot be opened for reading",
                         "an existing, readable .prm or .json file");
    }
    try
      {
        if (ends_with(file, ".json"))
          read_json(prm, file);
        else
          prm.parse_input(file, "", false, false);
      }
    catch (const dealii::ExceptionBase &e)
      {
        throw InputError(file, "", plain_message(e));
      }
    catch (const std::exception &e)
      {
        throw InputError(file, "", e.what());
      }

    for (const auto &[path, value] : command_line.overrides)
      {
        std::vector<std::string> parts;
        std::string              part;
        std::istringstream       in(path);
        while (std::getline(in, part, '/'))
          parts.push_back(part);
        unsigned int entered = 0;
        try
          {
            for (; entered + 1 < parts.size(); ++entered)
              prm.enter_subsection(parts[entered]);
            prm.set(parts.back(), value);
          }
        catch (const dealii::ExceptionBase &e)
          {
            for (; entered > 0; --entered)
              prm.leave_subsection();
            throw InputError("command line",
                             "--set " + path + "=" + value,
                             plain_message(e));
          }
        for (; entered > 0; --entered)
          prm.leave_subsection();
      }
  }

  std::string
  read_case(dealii::ParameterHandler &prm,
            const CommandLine        &command_line,
            const CaseKind            kind)
  {
    const std::string name = kind == CaseKind::run ? "run" : "mould";
    if (command_line.arguments.size() != 1)
      throw InputError("command line",
                       name,
                       "needs exactly one case file",
                       "sphcast " + name + " CASE.prm [options]");
    const std::string file = command_line.arguments[0];
    declare_case_parameters(prm, kind);
    read_case_file(prm, file, command_line);
    return file;
  }

  std::string
  output_directory(dealii::ParameterHandler &prm,
                   const CommandLine        &command_line)
  {
    if (!command_line.output_directory.empty())
      return command_line.output_directory;
    prm.enter_subsection("Output");
    const std::string d = prm.get("Directory");
    prm.leave_subsection();
    return d.empty() ? "results/" + prm.get("Case name") : d;
  }
} // namespace sphcast
