// The profile of a run (summary.json "profile") and the `profile` benchmark:
// the coupled gravity-plate case, shortened, run as a child `sphcast run`.
#include "benchmarks.h"

#include <filesystem>
#include <fstream>
#include <map>
#include <sphcast/common/section_timer.h>
#include <stdexcept>

namespace sphcast
{
  namespace
  {
    /// The group a SectionTimer section is reported under.
    std::string
    group_of(const std::string &section)
    {
      if (section == "sph_neighbour_search")
        return "neighbour_search";
      if (section == "sph_forces")
        return "sph_forces";
      if (section == "sph_integration")
        return "sph_integration";
      if (section == "module:heat_conduction_cleary1999")
        return "heat";
      // The melt-mould pair heat (an SPH module) and the exchange around
      // it (sampling the mould, state, ledger).
      if (section.rfind("module:coupling", 0) == 0 ||
          section == "coupling_exchange" || section == "coupling_response")
        return "coupling";
      if (section == "fem_solve")
        return "fem_solve";
      if (section == "output")
        return "output";
      // The fill's indicators (the free surface's history): part of the
      // step's cost.
      if (section == "sph_fill_indicators")
        return "indicators";
      return "other";
    }

    const std::vector<std::string> groups = {"neighbour_search",
                                             "sph_forces",
                                             "sph_integration",
                                             "heat",
                                             "coupling",
                                             "fem_solve",
                                             "indicators",
                                             "output",
                                             "other"};
  } // namespace

  nlohmann::json
  run_profile_json()
  {
    const auto     totals   = SectionTimer::totals();
    double         total    = 0.;
    nlohmann::json sections = nlohmann::json::object();
    for (const auto &[name, s] : totals)
      total += s;
    std::map<std::string, double> by_group;
    for (const auto &[name, s] : totals)
      {
        sections[name] = {{"seconds", s},
                          {"share", total > 0 ? s / total : 0.}};
        by_group[group_of(name)] += s;
      }
    nlohmann::json g = nlohmann::json::object();
    for (const auto &name : groups)
      g[name] = {{"seconds", by_group[name]},
                 {"share", total > 0 ? by_group[name] / total : 0.}};
    // The step: everything but output and the run loop's own work.
    const double step = total - by_group["output"] - by_group["other"];
    const double coupling_share_of_step =
      step > 0 ? by_group["coupling"] / step : 0.;
    return {{"total_seconds", total},
            {"sections", sections},
            {"groups", g},
            {"coupling_share_of_step", coupling_share_of_step},
            {"coupling_under_5_percent_of_step",
             coupling_share_of_step < 0.05}};
  }

  namespace bench
  {
    namespace
    {
      BenchTable
      profile(const CommandLine &cl)
      {
        const std::string prm = find_file({"input/gravity_plate_2d.prm"});
        if (prm.empty())
          throw std::runtime_error("profile: input/gravity_plate_2d.prm not "
                                   "found");
        const auto dir = std::filesystem::path(cl.output_directory.empty() ?
                                                 "results/bench" :
                                                 cl.output_directory) /
                         "profile_gravity_plate_2d";
        std::filesystem::create_directories(dir);
        // A tenth (quick: a fifteenth) of the 3 s case: filling, first
        // contact and heat flow into the mould, with output at the case's
        // interval.
        const double end_time = cl.quick ? 0.2 : 0.3;
        const int    status   = run_self(
          "",
          "run '" + prm + "' --set 'Time/End time=" + std::to_string(end_time) +
            "' --output '" + dir.string() + "'" +
            (cl.threads > 0 ? " --threads " + std::to_string(cl.threads) : ""),
          (dir / "stdout.txt").string());
        std::ifstream in(dir / "summary.json");
        if (status != 0 || !in)
          throw std::runtime_error("profile: sphcast run failed, see " +
                                   (dir / "stdout.txt").string());
        const nlohmann::json s = nlohmann::json::parse(in);
        const auto          &p = s.at("profile");
        BenchTable           t;
        t.label_column = "section";
        t.columns      = {"seconds",
                          "share",
                          "wall_time_s",
                          "end_time_s",
                          "steps",
                          "particles",
                          "mould_dofs"};
        auto add = [&](const std::string &label, const nlohmann::json &x) {
          t.labels.push_back(label);
          t.rows.push_back({x.at("seconds").get<double>(),
                            x.at("share").get<double>(),
                            s.at("wall_time_s").get<double>(),
                            s.at("end_time_s").get<double>(),
                            s.at("steps").get<double>(),
                            s.at("particles").get<double>(),
                            s.at("mould_dofs").get<double>()});
        };
        for (const auto &name : groups)
          add(name, p.at("groups").at(name));
        for (const auto &[name, x] : p.at("sections").items())
          add("section:" + name, x);
        add("coupling_share_of_step",
            {{"seconds", 0.}, {"share", p.at("coupling_share_of_step")}});
        return t;
      }
    } // namespace

    Benchmark
    profile_benchmark()
    {
      return {"profile",
              "share of wall time by phase of the coupled gravity plate "
              "(input/gravity_plate_2d.prm, shortened): neighbour search, SPH "
              "forces, heat, coupling, FEM solve, output",
              profile};
    }
  } // namespace bench
} // namespace sphcast
