// The `time_to_solution` benchmark: the casting cases from pour to fully
// solid, each a child `sphcast run`, with the wall time of each phase
// (summary.json profile.phases).
#include "benchmarks.h"

#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>

namespace sphcast
{
  namespace bench
  {
    namespace
    {
      /// One run of the benchmark: a case of input/ and what it sets.
      struct TimeToSolutionRun
      {
        std::string label;
        std::string case_file;
        /// `--set` arguments, each "Section/Name=value".
        std::vector<std::string> settings;
      };

      double
      number_or_nan(const nlohmann::json &v)
      {
        return v.is_number() ? v.get<double>() :
                               std::numeric_limits<double>::quiet_NaN();
      }

      /**
       * The runs: the 2D main case and the 3D gravity plate with their
       * defaults (the thermal phase implicit), and the 2D main case with the
       * explicit thermal phase, the integration it replaced, in the same
       * benchmark run. --quick: the first 0.5 s of the 2D case and 0.05 s
       * of the 3D case, the flow phase's rate only (the two integrations
       * at rest do not differ there).
       */
      std::vector<TimeToSolutionRun>
      runs(const bool quick)
      {
        const std::string plate_2d = "input/gravity_plate_2d.prm",
                          plate_3d = "input/gravity_plate_3d.prm";
        std::vector<TimeToSolutionRun> r;
        if (quick)
          return {{"gravity_plate_2d", plate_2d, {"Time/End time=0.5"}},
                  {"gravity_plate_3d", plate_3d, {"Time/End time=0.05"}}};
        r.push_back({"gravity_plate_2d", plate_2d, {}});
        r.push_back({"gravity_plate_2d_explicit_at_rest",
                     plate_2d,
                     {"Heat/Integration at rest=Explicit"}});
        r.push_back({"gravity_plate_3d", plate_3d, {}});
        return r;
      }

      BenchTable
      time_to_solution(const CommandLine &cl)
      {
        BenchTable t;
        t.label_column = "run";
        t.columns      = {"dim",
                          "end_time_s",
                          "fill_time_s",
                          "fully_solid_s",
                          "wall_time_s",
                          "flow_wall_s",
                          "rest_wall_s",
                          "wall_at_fill_s",
                          "wall_at_fully_solid_s",
                          "steps",
                          "particles",
                          "threads"};
        const std::filesystem::path root(
          cl.output_directory.empty() ? "results/bench" : cl.output_directory);
        for (const TimeToSolutionRun &run : runs(cl.quick))
          {
            const std::string prm = find_file({run.case_file});
            if (prm.empty())
              throw std::runtime_error("time_to_solution: " + run.case_file +
                                       " not found");
            const auto dir = root / ("time_to_solution_" + run.label);
            std::filesystem::create_directories(dir);
            std::string args =
              "run '" + prm + "' --output '" + dir.string() + "'" +
              (cl.threads > 0 ? " --threads " + std::to_string(cl.threads) :
                                "");
            for (const std::string &s : run.settings)
              args += " --set '" + s + "'";
            const int status =
              run_self("", args, (dir / "stdout.txt").string());
            std::ifstream in(dir / "summary.json");
            if (status != 0 || !in)
              throw std::runtime_error("time_to_solution: sphcast run failed, "
                                       "see " +
                                       (dir / "stdout.txt").string());
            const nlohmann::json s      = nlohmann::json::parse(in);
            const auto          &phases = s.at("profile").at("phases");
            t.labels.push_back(run.label);
            t.rows.push_back(
              {s.at("dim").get<double>(),
               s.at("end_time_s").get<double>(),
               number_or_nan(s.value("fill_time_s", nlohmann::json())),
               number_or_nan(
                 s.value("time_to_full_solidification_s", nlohmann::json())),
               s.at("wall_time_s").get<double>(),
               phases.at("flow_wall_s").get<double>(),
               phases.at("rest_wall_s").get<double>(),
               number_or_nan(phases.at("wall_at_fill_s")),
               number_or_nan(phases.at("wall_at_fully_solid_s")),
               s.at("steps").get<double>(),
               s.at("particles").get<double>(),
               static_cast<double>(cl.threads)});
          }
        return t;
      }
    } // namespace

    Benchmark
    time_to_solution_benchmark()
    {
      return {"time_to_solution",
              "the casting cases from pour to fully solid "
              "(input/gravity_plate_2d.prm with the implicit and the explicit "
              "thermal phase, input/gravity_plate_3d.prm): wall time of the "
              "flow phase, of the thermal phase, to the fill time and to "
              "fully solid; run only when named (an hour and a half)",
              time_to_solution,
              true};
    }
  } // namespace bench
} // namespace sphcast
