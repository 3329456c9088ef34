// `sphcast run CASE.prm`: an SPH scene, with the mould and the coupling when
// the case has a mould.
#include "case_input.h"
#include "commands.h"
#include "particle_output.h"
#include "run_output.h"
#include "coupling_parameters.h"
#include "heat_parameters.h"
#include "sph_parameters.h"

#include <sphcast/common/input_error.h>
#include <sphcast/common/progress.h>
#include <sphcast/coupling/melt_mould_coupling.h>
#include <sphcast/fem/mould_settings.h>
#include <sphcast/fem/mould_solver.h>
#include <sphcast/sph/heat_physics_module.h>
#include <sphcast/sph/simulation.h>

#include <deal.II/base/data_out_base.h>

#include <sphcast/common/atomic_file.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <iostream>
#include <sstream>

namespace sphcast
{
  namespace
  {
    /// Where a run writes: --output, else Output/Directory, else
    /// results/<Case name>.
    std::string
    output_directory(dealii::ParameterHandler &prm, const CommandLine &cl)
    {
      if (!cl.output_directory.empty())
        return cl.output_directory;
      prm.enter_subsection("Output");
      const std::string d = prm.get("Directory");
      prm.leave_subsection();
      return d.empty() ? "results/" + prm.get("Case name") : d;
    }

    /**
     * The first particle whose state is not finite, as "particle ID
     * (index I): QUANTITY = VALUE", or empty when all are finite. A NaN must
     * stop a run with a diagnostic, not spread into the output.
     */
    template <int dim>
    std::string
    first_non_finite(const sph::Particles<dim> &p)
    {
      auto report = [&](std::size_t i, const char *what, double v) {
        std::ostringstream s;
        s << "particle " << p.id[i] << " (index " << i << "): " << what
          << " = " << v;
        return s.str();
      };
      for (std::size_t i = 0; i < p.n_particles(); ++i)
        {
          for (int d = 0; d < dim; ++d)
            {
              if (!std::isfinite(p.position[i][d]))
                return report(i, "position", p.position[i][d]);
              if (!std::isfinite(p.velocity[i][d]))
                return report(i, "velocity", p.velocity[i][d]);
            }
          if (!std::isfinite(p.density[i]))
            return report(i, "density", p.density[i]);
          if (!std::isfinite(p.pressure[i]))
            return report(i, "pressure", p.pressure[i]);
          if (p.heat_enabled && !std::isfinite(p.temperature[i]))
            return report(i, "temperature", p.temperature[i]);
        }
      return "";
    }

    template <int dim>
    int
    run_scene(dealii::ParameterHandler &prm,
              const CommandLine        &cl,
              const std::string        &file)
    {
      // Everything that can be wrong with the input is found here, before
      // the output directory exists.
      sph::SceneSettings scene = parse_sph_parameters(prm, file);
      scene.dimension          = dim;
      if (cl.threads > 0)
        scene.n_threads = cl.threads;
      prm.enter_subsection("Time");
      const double end_time    = prm.get_double("End time");
      const double max_step    = prm.get_double("Time step");
      prm.leave_subsection();
      prm.enter_subsection("Output");
      const double field_interval = prm.get_double("Interval");
      const double probe_interval = prm.get_double("Probe interval");
      prm.leave_subsection();
      if (max_step > 0 && (scene.max_time_step <= 0 || max_step < scene.max_time_step))
        scene.max_time_step = max_step;

      const sph::HeatSettings heat = parse_heat_parameters(prm, file);
      scene.heat_enabled           = heat.enabled;
      scene.solidification_enabled =
        heat.enabled && heat.solidification.enabled;
      const bool with_mould = mould_enabled(prm);
      if (with_mould && !heat.enabled)
        throw InputError(file,
                         "Mould/Enabled",
                         "a mould exchanges heat with the melt, so it needs "
                         "Heat/Enabled = true",
                         "Mould/Enabled = false, or Heat/Enabled = true");
      const coupling::CouplingSettings coupling_settings =
        parse_coupling_parameters(prm, file);
      fem::MouldSettings mould_settings;
      if (with_mould)
        mould_settings = fem::parse_mould_parameters(prm, file, false);

      sph::Simulation<dim> sim(scene);
      std::shared_ptr<sph::HeatPhysicsModule<dim>> heat_module;
      if (heat.enabled)
        {
          heat_module = std::make_shared<sph::HeatPhysicsModule<dim>>(heat);
          sim.add_module(heat_module);
          // The coupling is the only path between melt and mould.
          if (with_mould)
            heat_module->solver().set_wall_type(
              coupling_settings.mould_material,
              sph::ThermalWallType::adiabatic,
              0.);
        }
      std::unique_ptr<fem::MouldSolver<dim>>             mould;
      std::unique_ptr<coupling::MeltMouldCoupling<dim>> coupler;
      if (with_mould)
        {
          mould = std::make_unique<fem::MouldSolver<dim>>(mould_settings,
                                                          MPI_COMM_WORLD);
          coupler = std::make_unique<coupling::MeltMouldCoupling<dim>>(
            sim, heat_module, *mould, coupling_settings);
        }

      const std::string case_name = prm.get("Case name");
      RunOutput         out(output_directory(prm, cl), case_name);
      out.write_parameters(prm);
      {
        std::ostringstream s;
        s << "sphcast run " << file << ": " << dim << "D, "
          << sim.n_fluid_particles() << " fluid of "
          << sim.particles().n_particles() << " particles, dp = "
          << sim.particle_spacing() << " m, h = " << sim.smoothing_length()
          << " m, c0 = " << sim.sound_speed() << " m/s, output in "
          << out.directory();
        if (mould)
          s << "\n  mould: " << mould->n_cells() << " cells, "
            << mould->n_dofs() << " DoFs; "
            << coupler->n_mould_wall_particles()
            << " wall particles stand for it; K = "
            << coupling_settings.sph_steps_per_coupling_step;
        out.log(s.str());
      }

      ParticleOutput<dim> particle_output(out.directory(), "particles");
      std::vector<std::pair<double, std::string>> mould_records;
      auto casting_fields = [&]() {
        std::vector<typename ParticleOutput<dim>::Field> f;
        if (!heat_module || !heat.solidification.enabled)
          return f;
        const auto &co = heat_module->solver().casting_outputs();
        const auto &p  = sim.particles();
        f.emplace_back("solidification_time_s",
                       std::vector<double>(p.n_particles()));
        f.emplace_back("niyama", std::vector<double>(p.n_particles()));
        f.emplace_back("cooling_rate_K_per_s",
                       std::vector<double>(p.n_particles()));
        for (std::size_t i = 0; i < p.n_particles(); ++i)
          {
            const auto &r = co.record(p.id[i]);
            f[0].second[i] = r.local_solidification_time();
            f[1].second[i] = r.niyama;
            f[2].second[i] = r.cooling_rate;
          }
        return f;
      };
      auto write_fields = [&]() {
        particle_output.write(sim.particles(), sim.time(), casting_fields());
        if (mould)
          {
            mould_records.emplace_back(
              sim.time(),
              mould->write_output(out.directory(),
                                  static_cast<unsigned>(mould_records.size())));
            write_file_atomically(out.path("mould.pvd"), [&](std::ostream &o) {
              dealii::DataOutBase::write_pvd_record(o, mould_records);
            });
          }
      };
      write_fields();
      auto &ledger = out.csv("ledger",
                             {"time_s",
                              "kinetic_energy_J",
                              "potential_energy_J",
                              "elastic_energy_J",
                              "mass_injected_kg",
                              "mass_inside_kg",
                              "mass_removed_kg",
                              "fill_fraction",
                              "max_density_error",
                              "leaked_particles"});
      auto add_ledger_row = [&](const sph::Diagnostics &d) {
        ledger.add_row({sim.time(),
                        d.kinetic_energy,
                        d.potential_energy,
                        d.elastic_energy,
                        d.mass_injected,
                        d.mass_inside,
                        d.mass_removed,
                        d.fill_fraction,
                        d.max_density_error,
                        static_cast<double>(d.n_leaked)});
      };
      const sph::Diagnostics initial = sim.diagnostics();
      add_ledger_row(initial);

      // Thermal ledger: the melt's energy, what went to walls and mould.
      CsvSeries *thermal_csv = nullptr;
      if (heat_module)
        thermal_csv = &out.csv("thermal",
                               {"time_s",
                                "melt_enthalpy_J",
                                "heat_to_walls_J",
                                "mean_solid_fraction",
                                "heat_into_mould_J",
                                "mould_stored_energy_J",
                                "coupling_step_relative_error"});
      CsvSeries *probe_csv = nullptr;
      if (mould && !mould->probe_names().empty())
        {
          std::vector<std::string> columns{"time_s"};
          for (const auto &n : mould->probe_names())
            columns.push_back(n + "_C");
          probe_csv = &out.csv("mould_probes", columns);
        }
      double time_fully_solid = std::numeric_limits<double>::quiet_NaN();
      double peak_mould_probe = -std::numeric_limits<double>::infinity();
      double last_step_error  = 0.;
      auto add_thermal_rows = [&]() {
        if (thermal_csv)
          {
            const auto &l  = heat_module->solver().ledger();
            const double f = heat_module->solver().mean_solid_fraction(sim.particles());
            if (heat.solidification.enabled && f >= 1. - 1e-12 &&
                std::isnan(time_fully_solid))
              time_fully_solid = sim.time();
            thermal_csv->add_row({sim.time(),
                                  l.content,
                                  l.heat_to_walls,
                                  f,
                                  coupler ? coupler->interface_heat() : 0.,
                                  mould ? mould->stored_energy() : 0.,
                                  last_step_error});
          }
        if (probe_csv)
          {
            std::vector<double> row{sim.time()};
            for (const double T : mould->probe_temperatures())
              {
                row.push_back(T - 273.15);
                peak_mould_probe = std::max(peak_mould_probe, T - 273.15);
              }
            probe_csv->add_row(row);
          }
      };
      add_thermal_rows();

      Progress    progress(end_time, case_name, std::cout);
      double      next_field = field_interval;
      double      next_probe = probe_interval;
      std::string failure;
      double      max_mass_error = 0.;
      unsigned long long particle_steps = 0;
      while (sim.time() < end_time * (1. - 1e-12))
        {
          const unsigned long steps_before = sim.n_steps();
          if (coupler)
            {
              coupler->step();
              last_step_error = coupler->ledger().n_steps() > 0 ?
                                  coupler->ledger().max_step_relative_error() :
                                  0.;
            }
          else
            sim.step();
          particle_steps += (sim.n_steps() - steps_before) *
                            sim.particles().n_particles();
          progress.update(sim.time(), sim.n_steps());
          const bool probe_now = sim.time() >= next_probe - 1e-15;
          const bool field_now =
            field_interval > 0 && sim.time() >= next_field - 1e-15;
          if (probe_now || field_now)
            {
              const sph::Diagnostics d = sim.diagnostics();
              add_ledger_row(d);
              add_thermal_rows();
              if (d.mass_injected > 0)
                max_mass_error = std::max(
                  max_mass_error,
                  std::abs(d.mass_injected - d.mass_inside - d.mass_removed) /
                    d.mass_injected);
              const std::string bad = first_non_finite(sim.particles());
              if (!bad.empty())
                {
                  std::ostringstream s;
                  s << "step " << sim.n_steps() << ", t = " << sim.time()
                    << " s: non-finite state: " << bad;
                  failure = s.str();
                  break;
                }
              if (d.n_leaked > 0)
                {
                  std::ostringstream s;
                  s << "step " << sim.n_steps() << ", t = " << sim.time()
                    << " s: " << d.n_leaked
                    << " fluid particles left the domain or entered a wall";
                  failure = s.str();
                  break;
                }
              while (next_probe <= sim.time())
                next_probe += probe_interval > 0 ? probe_interval : 1e300;
            }
          if (field_now && failure.empty())
            {
              write_fields();
              out.flush_csv();
              while (next_field <= sim.time())
                next_field += field_interval;
            }
        }
      progress.finish(sim.time(), sim.n_steps());
      if (failure.empty())
        {
          add_thermal_rows();
          write_fields();
        }
      out.flush_csv();

      const sph::Diagnostics d    = sim.diagnostics();
      const double           wall = progress.elapsed();
      auto                  &s    = out.summary();
      s["dim"]                    = dim;
      s["status"]                 = failure.empty() ? "completed" : "failed";
      if (!failure.empty())
        s["failure"] = failure;
      s["end_time_s"]                 = sim.time();
      s["steps"]                      = sim.n_steps();
      s["wall_time_s"]                = wall;
      s["particles"]                  = sim.particles().n_particles();
      s["fluid_particles"]            = sim.n_fluid_particles();
      s["mould_dofs"]                 = mould ? mould->n_dofs() : 0ul;
      s["particle_steps_per_second"]  = wall > 0 ? particle_steps / wall : 0.;
      s["peak_memory_bytes"]          = peak_memory_bytes();
      s["bytes_per_particle"]         = sim.bytes_per_particle();
      if (coupler)
        {
          s["energy_balance_relative_error"] =
            coupler->ledger().max_step_relative_error();
          s["energy_ledger_J"] = {
            {"melt_change", coupler->ledger().melt_energy_change()},
            {"mould_change", coupler->ledger().mould_energy_change()},
            {"outer_loss", coupler->ledger().outer_heat_loss()},
            {"interface_heat", coupler->interface_heat()},
            {"run_relative_error", coupler->ledger().run_relative_error()},
            {"max_step_relative_error",
             coupler->ledger().max_step_relative_error()}};
        }
      else if (heat_module)
        {
          const auto &l = heat_module->solver().ledger();
          s["energy_balance_relative_error"] = std::abs(l.relative_imbalance());
          s["energy_ledger_J"] = {{"initial_content", l.initial_content},
                                  {"content", l.content},
                                  {"heat_to_walls", l.heat_to_walls},
                                  {"net_inflow", l.net_inflow}};
        }
      else
        s["energy_balance_relative_error"] = nullptr;
      if (heat_module)
        {
          s["mean_solid_fraction"] =
            heat_module->solver().mean_solid_fraction(sim.particles());
          s["time_to_full_solidification_s"] =
            std::isnan(time_fully_solid) ? nlohmann::json(nullptr) :
                                           nlohmann::json(time_fully_solid);
          s["frozen_particles"] = heat_module->solver().n_frozen();
        }
      if (mould)
        {
          s["mould_cells"] = mould->n_cells();
          s["peak_mould_probe_temperature_C"] =
            std::isfinite(peak_mould_probe) ? nlohmann::json(peak_mould_probe) :
                                              nlohmann::json(nullptr);
        }
      s["mass_balance_relative_error"]   = max_mass_error;
      s["mass_ledger_kg"] = {{"injected", d.mass_injected},
                             {"inside", d.mass_inside},
                             {"removed", d.mass_removed}};
      s["mechanical_energy_J"] = {
        {"initial",
         initial.kinetic_energy + initial.potential_energy +
           initial.elastic_energy},
        {"final", d.kinetic_energy + d.potential_energy + d.elastic_energy}};
      s["leaked_particles"] = d.n_leaked;
      s["fill_fraction"]    = d.fill_fraction;
      s["physics"]          = sim.physics();
      nlohmann::json probes = nlohmann::json::object();
      const auto     names  = sim.probe_names();
      const auto     times  = sim.probe_arrival_times();
      for (std::size_t i = 0; i < names.size(); ++i)
        probes[names[i]] = std::isfinite(times[i]) ? nlohmann::json(times[i]) :
                                                     nlohmann::json(nullptr);
      s["probe_arrival_times_s"] = probes;
      if (!s.contains("errors"))
        s["errors"] = nlohmann::json::object();
      out.write_summary();

      if (!failure.empty())
        {
          out.log("sphcast: run stopped: " + failure);
          return 1;
        }
      std::ostringstream msg;
      msg << "done: " << sim.n_steps() << " steps in " << wall << " s ("
          << s["particle_steps_per_second"].get<double>()
          << " particle-steps/s); results in " << out.directory();
      out.log(msg.str());
      return 0;
    }
  } // namespace

  int
  run_scene_command(const CommandLine &cl)
  {
    if (cl.arguments.size() != 1)
      throw InputError("command line",
                       "run",
                       "needs exactly one case file",
                       "sphcast run CASE.prm [options]");
    const std::string        file = cl.arguments[0];
    dealii::ParameterHandler prm;
    declare_case_parameters(prm, CaseKind::run);
    read_case_file(prm, file, cl);
    if (prm.get_integer("Dimension") == 2)
      return run_scene<2>(prm, cl, file);
    return run_scene<3>(prm, cl, file);
  }
} // namespace sphcast
