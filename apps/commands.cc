#include "commands.h"

#include "case_input.h"
#include "mould_command.h"
#include "prepare_command.h"

#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sphcast/common/input_error.h>
#include <sphcast/prepare/prepare_settings.h>
#include <sstream>


namespace sphcast
{
  namespace
  {
    const char *const usage =
      R"(sphcast: SPH casting simulation (melt flow, solidification, mould conduction)

Usage:
  sphcast run CASE.prm [options]       a scene: SPH melt, with mould FEM and
                                       coupling when the case has a mould
  sphcast mould CASE.prm [options]     stand-alone mould thermal analysis
  sphcast prepare PART.prm [options]   from a part STL/STEP and its gating to
                                       a mould mesh, SPH cavity and case
  sphcast verify [NAME...] [options]   verification suite: table + verify.json,
                                       exit status 1 if any check fails
  sphcast bench [NAME...] [options]    speed against error (CSV, JSON, PNG)
  sphcast params [run|mould|prepare]   every parameter: documentation, unit,
                                       default, allowed range
  sphcast --help | --version

Options:
  --set "Section/Name=value"   override a parameter of CASE.prm (repeatable)
  --threads N                  threads for SPH loops and deal.II tasks
  --output DIR                 output directory (default: Output/Directory,
                               else results/<Case name>)
  --quick                      short variants of verify and bench
  --restart DIR                run: continue from the checkpoint of a run
                               (DIR: its output directory or DIR/checkpoint);
                               output continues in DIR unless --output

Exit status: 0 success, 1 failed run or verification, 2 bad input.
Cases: input/*.prm. Outputs: summary.json, log.txt, parameters.prm, *.csv,
ParaView series (*.pvd) in the output directory.
)";
  } // namespace

  int
  run_params_command(const CommandLine &command_line)
  {
    const std::string which =
      command_line.arguments.empty() ? "run" : command_line.arguments[0];
    if (which != "run" && which != "mould" && which != "prepare")
      throw InputError("command line",
                       "params " + which,
                       "unknown parameter set",
                       "run, mould, prepare");
    dealii::ParameterHandler prm;
    if (which == "prepare")
      prepare::PrepareSettings::declare_parameters(prm);
    else
      declare_case_parameters(prm,
                              which == "run" ? CaseKind::run : CaseKind::mould);
    // deal.II's JSON listing has, per entry, the default, the pattern and
    // the documentation; print them as one readable block per parameter.
    std::ostringstream json;
    prm.print_parameters(json, dealii::ParameterHandler::JSON);
    const nlohmann::json tree = nlohmann::json::parse(json.str());
    std::cout << "Parameters of `sphcast " << which
              << "` (Section/Name = default; allowed values; documentation)\n";
    std::function<void(const nlohmann::json &, const std::string &)> walk =
      [&](const nlohmann::json &node, const std::string &path) {
        for (auto it = node.begin(); it != node.end(); ++it)
          {
            const std::string name =
              path.empty() ? it.key() : path + "/" + it.key();
            if (!it->is_object())
              continue;
            if (it->contains("value") && (*it)["value"].is_string())
              {
                const auto &e = *it;
                std::cout << "\n"
                          << name << " = "
                          << e.value("default_value",
                                     e["value"].get<std::string>())
                          << "\n    allowed: "
                          << e.value("pattern_description", std::string("?"))
                          << "\n    " << e.value("documentation", std::string())
                          << "\n";
              }
            else
              walk(*it, name);
          }
      };
    walk(tree, "");
    return 0;
  }

  int
  run_command(const CommandLine &command_line)
  {
    const std::string &c = command_line.command;
    if (c == "help")
      {
        std::cout << usage;
        return 0;
      }
    if (c == "version")
      {
        std::cout << "sphcast " << SPHCAST_VERSION << '\n';
        return 0;
      }
    if (c == "params")
      return run_params_command(command_line);
    if (c == "run")
      return run_scene_command(command_line);
    if (c == "mould")
      {
        return run_mould_command(command_line);
      }
    if (c == "prepare")
      return run_prepare_command(command_line);
    if (c == "verify")
      return run_verify_command(command_line);
    if (c == "bench")
      return run_bench_command(command_line);
    throw InputError("command line",
                     c,
                     "unknown sub-command",
                     "run, mould, prepare, verify, bench, params, "
                     "--help, --version");
  }
} // namespace sphcast
