// `sphcast mould CASE.prm`: the mould on its own, heated through the cavity
// by a prescribed melt history or by die-casting cycles.
#include "mould_command.h"

#include "case_input.h"
#include "run_output.h"

#include <cmath>
#include <deal.II/base/data_out_base.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sphcast/common/atomic_file.h>
#include <sphcast/common/input_error.h>
#include <sphcast/common/progress.h>
#include <sphcast/common/units.h>
#include <sphcast/fem/mould_settings.h>
#include <sphcast/fem/mould_solver.h>
#include <sstream>

namespace sphcast
{
  namespace
  {
    /// What the case models, for summary.json.
    std::vector<std::string>
    physics_of(const fem::MouldSettings &s)
    {
      std::vector<std::string> p         = {"mould_conduction"};
      bool                     nonlinear = false;
      for (const auto &m : s.materials)
        nonlinear = nonlinear || !m.second.is_linear();
      if (nonlinear)
        p.emplace_back("temperature_dependent_properties");
      bool radiation = false;
      for (const auto &b : s.boundaries)
        {
          std::string name = fem::boundary_type_name(b.type);
          for (auto &c : name)
            if (c == ' ')
              c = '_';
          if (b.type != fem::BoundaryType::adiabatic &&
              std::find(p.begin(), p.end(), name) == p.end())
            p.push_back(name);
          radiation = radiation || (b.emissivity > 0. &&
                                    b.type != fem::BoundaryType::temperature &&
                                    b.type != fem::BoundaryType::heat_flux);
        }
      if (radiation && std::find(p.begin(), p.end(), "radiation") == p.end())
        p.emplace_back("radiation");
      if (s.n_cycles > 0)
        p.emplace_back("die_cycling");
      else if (s.cavity_condition.type == fem::BoundaryType::melt_contact)
        p.emplace_back("melt_contact_ihtc");
      p.emplace_back(s.time_scheme == fem::TimeScheme::arkode ? "arkode" :
                                                                "theta_scheme");
      if (s.adaptive_refinement)
        p.emplace_back("adaptive_refinement");
      return p;
    }

    /// The Time and Output settings of a mould case.
    struct MouldRunSettings
    {
      /// Time/End time [s], or the cycles' duration.
      double end_time = 0.;
      /// Time/Time step [s].
      double max_step = 0.;
      /// Output/Interval and Output/Probe interval [s].
      double field_interval = 0., probe_interval = 0.;
    };

    /// Read and check the Time and Output sections of @p prm for @p settings.
    MouldRunSettings
    read_mould_run_settings(dealii::ParameterHandler &prm,
                            const std::string        &file,
                            const fem::MouldSettings &settings)
    {
      MouldRunSettings r;
      prm.enter_subsection("Time");
      r.end_time = prm.get_double("End time");
      r.max_step = prm.get_double("Time step");
      prm.leave_subsection();
      prm.enter_subsection("Output");
      r.field_interval = prm.get_double("Interval");
      r.probe_interval = prm.get_double("Probe interval");
      prm.leave_subsection();
      if (!(r.max_step > 0.))
        throw InputError(file,
                         "Time/Time step",
                         "the mould solver needs a positive time step",
                         "> 0 [s]");
      if (settings.n_cycles > 0)
        r.end_time = settings.n_cycles * settings.cycle_period();
      if (!(r.end_time > 0.))
        throw InputError(file, "Time/End time", "must be positive", "> 0 [s]");
      return r;
    }

    /**
     * One run of `sphcast mould`: the solver, its series (probes, ledger,
     * die cycles; written by the root rank) and fields, the time loop and
     * the summary.
     */
    template <int dim>
    class MouldRun
    {
    public:
      /// Build the solver (every check of the input happens here, before
      /// the output directory exists), then the output.
      MouldRun(dealii::ParameterHandler &prm,
               const CommandLine        &cl,
               const std::string        &file,
               const fem::MouldSettings &settings);

      /// The time loop and the summary; returns the exit status.
      int
      run();

    private:
      /// The first line of the log.
      void
      log_start(const std::string &file);

      /// The probe and ledger rows now; returns the stored energy [J].
      double
      record();

      /// The mould's fields now, with the PVD collection.
      void
      write_fields();

      /// The next step: Time/Time step, landing on the end and on every
      /// phase change of a die cycle.
      double
      next_step() const;

      /// Close the die cycle that ended now: its probes and the change from
      /// the previous cycle.
      void
      end_cycle();

      /// Fill and write summary.json; returns the exit status.
      int
      write_summary(const std::string &failure);

      const MPI_Comm                              comm = MPI_COMM_WORLD;
      const bool                                  root;
      const fem::MouldSettings                   &settings;
      const MouldRunSettings                      timing;
      const bool                                  cycling;
      const double                                period;
      const double                                eps;
      fem::MouldSolver<dim>                       solver;
      const std::string                           case_name;
      const std::string                           directory;
      std::unique_ptr<RunOutput>                  out;
      std::vector<std::string>                    names;
      CsvSeries                                  *probes     = nullptr;
      CsvSeries                                  *ledger     = nullptr;
      CsvSeries                                  *cycles_csv = nullptr;
      double                                      e0         = 0.;
      std::vector<std::pair<double, std::string>> records;
      std::unique_ptr<Progress>                   progress;
      unsigned long                               steps = 0;
      nlohmann::json      cycle_results = nlohmann::json::array();
      std::vector<double> previous_cycle;
      double              last_change = -1.;
      unsigned int        cycle       = 0;
    };



    template <int dim>
    MouldRun<dim>::MouldRun(dealii::ParameterHandler &prm,
                            const CommandLine        &cl,
                            const std::string        &file,
                            const fem::MouldSettings &settings)
      : root(dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
      , settings(settings)
      , timing(read_mould_run_settings(prm, file, settings))
      , cycling(settings.n_cycles > 0)
      , period(settings.cycle_period())
      , eps(1e-9 * std::max(timing.end_time, 1.))
      , solver(settings, comm)
      , case_name(prm.get("Case name"))
      , directory(output_directory(prm, cl))
      , names(solver.probe_names())
    {
      if (root)
        {
          out = std::make_unique<RunOutput>(directory, case_name);
          out->write_parameters(prm);
          log_start(file);
        }
      MPI_Barrier(comm);

      std::vector<std::string> probe_columns = {"time_s"};
      for (const auto &n : names)
        probe_columns.push_back(n + "_C");
      if (root)
        {
          probes = &out->csv("probes", probe_columns);
          ledger = &out->csv("ledger",
                             {"time_s",
                              "stored_energy_J",
                              "boundary_inflow_J",
                              "balance_error_J",
                              "cg_iterations",
                              "nonlinear_iterations"});
        }
      if (root && cycling)
        {
          std::vector<std::string> columns = {"cycle",
                                              "time_s",
                                              "max_change_K"};
          for (const auto &n : names)
            columns.push_back(n + "_C");
          cycles_csv = &out->csv("cycles", columns);
        }
      e0 = solver.stored_energy();
    }



    template <int dim>
    void
    MouldRun<dim>::log_start(const std::string &file)
    {
      std::ostringstream s;
      s << "sphcast mould " << file << ": " << dim << "D, " << solver.n_cells()
        << " cells, " << solver.n_dofs() << " DoFs (Q" << settings.fe_degree
        << "), " << dealii::Utilities::MPI::n_mpi_processes(comm)
        << " MPI rank(s), "
        << (settings.time_scheme == fem::TimeScheme::arkode ?
              "ARKODE" :
              "theta = " + std::to_string(settings.theta))
        << ", dt = " << timing.max_step << " s, end " << timing.end_time
        << " s";
      if (cycling)
        s << " (" << settings.n_cycles << " die cycles of " << period
          << " s; Time/End time is not used)";
      s << ", output in " << directory;
      out->log(s.str());
    }



    template <int dim>
    double
    MouldRun<dim>::record()
    {
      const auto   T = solver.probe_temperatures();
      const double e = solver.stored_energy();
      if (root)
        {
          std::vector<double> row = {solver.time()};
          for (const double v : T)
            row.push_back(kelvin_to_celsius(v));
          probes->add_row(row);
          ledger->add_row({solver.time(),
                           e - e0,
                           solver.boundary_heat_inflow(),
                           (e - e0) - solver.boundary_heat_inflow() -
                             solver.source_heat() -
                             solver.refinement_energy_change(),
                           double(solver.last_linear_iterations()),
                           double(solver.last_nonlinear_iterations())});
        }
      return e;
    }



    template <int dim>
    void
    MouldRun<dim>::write_fields()
    {
      if (!settings.write_fields)
        return;
      const std::string name = solver.write_output(directory, records.size());
      records.emplace_back(solver.time(), name);
      if (root)
        write_file_atomically(
          (std::filesystem::path(directory) / "mould.pvd").string(),
          [&](std::ostream &o) {
            dealii::DataOutBase::write_pvd_record(o, records);
          });
    }



    template <int dim>
    double
    MouldRun<dim>::next_step() const
    {
      const double t  = solver.time();
      double       dt = std::min(timing.max_step, timing.end_time - t);
      if (cycling)
        {
          // Land exactly on every phase change, so that each step belongs
          // to one phase.
          double boundary = std::floor(t / period + 1e-12) * period;
          for (const auto &phase : settings.cycle_phases)
            {
              boundary += phase.duration;
              if (boundary > t + eps)
                break;
            }
          dt = std::min(dt, boundary - t);
        }
      return dt;
    }



    template <int dim>
    void
    MouldRun<dim>::end_cycle()
    {
      ++cycle;
      const auto     T = solver.probe_temperatures();
      nlohmann::json c;
      c["cycle"]    = cycle;
      c["time_s"]   = solver.time();
      double change = 0.;
      for (unsigned int i = 0; i < T.size(); ++i)
        {
          c["probes_C"][names[i]] = kelvin_to_celsius(T[i]);
          if (!previous_cycle.empty())
            change = std::max(change, std::abs(T[i] - previous_cycle[i]));
        }
      c["max_change_K"] = previous_cycle.empty() ? nlohmann::json(nullptr) :
                                                   nlohmann::json(change);
      if (!previous_cycle.empty())
        last_change = change;
      cycle_results.push_back(c);
      if (root)
        {
          std::vector<double> row = {double(cycle),
                                     solver.time(),
                                     previous_cycle.empty() ? std::nan("") :
                                                              change};
          for (const double v : T)
            row.push_back(kelvin_to_celsius(v));
          cycles_csv->add_row(row);
          std::ostringstream s;
          s << "cycle " << cycle << " ends at " << solver.time() << " s";
          if (!previous_cycle.empty())
            s << ": largest probe change from the previous cycle " << change
              << " K";
          out->log(s.str());
        }
      previous_cycle = T;
    }



    template <int dim>
    int
    MouldRun<dim>::run()
    {
      record();
      write_fields();
      if (root)
        progress =
          std::make_unique<Progress>(timing.end_time, case_name, std::cout);
      double next_field =
        timing.field_interval > 0 ? timing.field_interval : 1e300;
      double      next_probe = timing.probe_interval;
      std::string failure;
      try
        {
          while (solver.time() < timing.end_time - eps)
            {
              solver.advance(next_step());
              ++steps;
              if (root)
                progress->update(solver.time(), steps);
              if (solver.time() >= next_probe - eps ||
                  solver.time() >= timing.end_time - eps)
                {
                  const double e = record();
                  if (!std::isfinite(e))
                    {
                      failure = "non-finite mould temperature at t = " +
                                std::to_string(solver.time()) + " s";
                      break;
                    }
                  while (next_probe <= solver.time() + eps)
                    next_probe +=
                      timing.probe_interval > 0 ? timing.probe_interval : 1e300;
                }
              if (cycling &&
                  std::abs(solver.time() - (cycle + 1) * period) < eps)
                end_cycle();
              if (solver.time() >= next_field - eps)
                {
                  write_fields();
                  if (root)
                    out->flush_csv();
                  while (next_field <= solver.time() + eps)
                    next_field += timing.field_interval;
                }
            }
        }
      catch (const std::runtime_error &e)
        {
          failure = e.what();
        }
      if (root)
        progress->finish(solver.time(), steps);
      if (failure.empty() &&
          (records.empty() || records.back().first < solver.time()))
        write_fields();
      return write_summary(failure);
    }



    template <int dim>
    int
    MouldRun<dim>::write_summary(const std::string &failure)
    {
      const double de = solver.stored_energy() - e0;
      const double q  = solver.boundary_heat_inflow() + solver.source_heat() +
                       solver.refinement_energy_change();
      const double norm = std::max(std::abs(de), std::abs(q));
      const auto   T    = solver.probe_temperatures();
      if (!root)
        return failure.empty() ? 0 : 1;

      out->flush_csv();
      const double wall = progress->elapsed();
      auto        &s    = out->summary();
      s["dim"]          = dim;
      s["status"]       = failure.empty() ? "completed" : "failed";
      if (!failure.empty())
        s["failure"] = failure;
      s["end_time_s"]  = solver.time();
      s["steps"]       = steps;
      s["wall_time_s"] = wall;
      s["particles"]   = 0;
      s["mould_dofs"]  = solver.n_dofs();
      s["mould_cells"] = solver.n_cells();
      s["mpi_ranks"]   = dealii::Utilities::MPI::n_mpi_processes(comm);
      s["particle_steps_per_second"] = 0;
      s["dof_steps_per_second"] =
        wall > 0 ? double(solver.n_dofs()) * steps / wall : 0.;
      s["peak_memory_bytes"] = peak_memory_bytes();
      s["energy_balance_relative_error"] =
        norm > 0 ? std::abs(de - q) / norm : 0.;
      s["mass_balance_relative_error"] = 0;
      s["energy_ledger_J"]             = {
                    {"stored_energy_change", de},
                    {"boundary_inflow", solver.boundary_heat_inflow()},
                    {"source", solver.source_heat()},
                    {"refinement", solver.refinement_energy_change()}};
      s["physics"]              = physics_of(settings);
      nlohmann::json probe_json = nlohmann::json::object();
      for (unsigned int i = 0; i < T.size(); ++i)
        probe_json[names[i]] = kelvin_to_celsius(T[i]);
      s["final_probe_temperatures_C"] = probe_json;
      if (cycling)
        {
          s["cycles"]                         = cycle_results;
          s["periodic_steady_state_change_K"] = last_change >= 0 ?
                                                  nlohmann::json(last_change) :
                                                  nlohmann::json(nullptr);
        }
      if (!s.contains("errors"))
        s["errors"] = nlohmann::json::object();
      out->write_summary();
      if (!failure.empty())
        {
          out->log("sphcast: mould run stopped: " + failure);
          return 1;
        }
      std::ostringstream msg;
      msg << "done: " << steps << " steps in " << wall << " s; energy balance "
          << s["energy_balance_relative_error"].get<double>()
          << " (relative); results in " << directory;
      out->log(msg.str());
      return 0;
    }
  } // namespace



  int
  run_mould_command(const CommandLine &cl)
  {
    dealii::ParameterHandler prm;
    const std::string        file = read_case(prm, cl, CaseKind::mould);
    const fem::MouldSettings settings =
      fem::parse_mould_parameters(prm, file, true);
    if (settings.dim == 2)
      return MouldRun<2>(prm, cl, file, settings).run();
    return MouldRun<3>(prm, cl, file, settings).run();
  }
} // namespace sphcast
