// `sphcast run CASE.prm`: an SPH scene, with the mould and the coupling when
// the case has a mould.
#include "benchmarks.h"
#include "case_input.h"
#include "checkpoint_file.h"
#include "commands.h"
#include "coupling_parameters.h"
#include "heat_parameters.h"
#include "particle_output.h"
#include "run_checkpoint.h"
#include "run_output.h"
#include "sph_parameters.h"

#include <algorithm>
#include <cmath>
#include <deal.II/base/data_out_base.h>
#include <deal.II/base/mpi.h>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <regex>
#include <sphcast/common/atomic_file.h>
#include <sphcast/common/input_error.h>
#include <sphcast/common/progress.h>
#include <sphcast/common/section_timer.h>
#include <sphcast/common/state_archive.h>
#include <sphcast/coupling/melt_mould_coupling.h>
#include <sphcast/fem/mould_settings.h>
#include <sphcast/fem/mould_solver.h>
#include <sphcast/sph/heat_physics_module.h>
#include <sphcast/sph/scene_geometry.h>
#include <sphcast/sph/simulation.h>
#include <sstream>
#include <tuple>

namespace sphcast
{
  namespace
  {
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
        s << "particle " << p.id[i] << " (index " << i << "): " << what << " = "
          << v;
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

    /// Whether @p b is the empty box (lower == upper in the first dim
    /// coordinates), the settings' "not given".
    template <int dim>
    bool
    sph_box_empty(const sph::Box &b)
    {
      for (int d = 0; d < dim; ++d)
        if (b.upper[d] > b.lower[d])
          return false;
      return true;
    }

    /**
     * Where the fluid particles that the simulation counts as leaked are.
     * The simulation counts a fluid particle more than half a spacing behind
     * a wall surface (or outside the domain) as leaked, but does not name
     * it; this rebuilds the scene geometry once (on the first count) and
     * applies the same test to find the deepest one.
     *
     * Half a spacing behind the surface is where the first row of dummy
     * wall particles sits: a melt particle squeezed in between them has not
     * left the mould, and WCSPH with Adami walls puts an isolated splash
     * particle there now and then (tests/sph/flow_scene_tests.cc, Jet50...,
     * issue 3). Beyond one spacing it has passed that row, which is a leak
     * by any reading: the run stops there (or outside the domain), and
     * counts the shallower ones as wall contacts.
     */
    template <int dim>
    class LeakInspector
    {
    public:
      LeakInspector(const sph::Simulation<dim> &simulation,
                    const std::string          &input_file)
        : sim(simulation)
        , file(input_file)
      {}

      /// The deepest leaked fluid particle: depth behind the surface or
      /// beyond the domain [m] (0: none), its index, and whether it is
      /// outside the domain box.
      struct Worst
      {
        double      depth   = 0.;
        std::size_t index   = 0;
        bool        outside = false;
      };

      Worst
      find()
      {
        const sph::SceneSettings &s  = sim.settings();
        const double              dp = sim.particle_spacing();
        if (!geometry)
          {
            geometry = std::make_unique<sph::SceneGeometry<dim>>(s, file);
            // The box the simulation's own count uses (with its wall
            // layers: a thin plate's 10 % alone lay inside its walls).
            std::tie(lo, hi) = sim.domain();
          }
        const auto &p = sim.particles();
        Worst       w;
        for (std::size_t i = 0; i < p.n_particles(); ++i)
          {
            if (p.kind[i] != sph::ParticleKind::fluid)
              continue;
            double depth = 0.;
            bool   out   = false;
            for (int d = 0; d < dim; ++d)
              if (!s.periodic[d])
                {
                  depth = std::max({depth,
                                    lo[d] - p.position[i][d],
                                    p.position[i][d] - hi[d]});
                  out =
                    out || p.position[i][d] < lo[d] || p.position[i][d] > hi[d];
                }
            if (!out)
              {
                const double dist = geometry->distance(p.position[i]);
                if (dist < -0.5 * dp)
                  depth = -dist;
              }
            if (depth > w.depth)
              w = {depth, i, out};
          }
        return w;
      }

      /// "particle ID at (x, y) m, speed V m/s, D mm inside a wall".
      std::string
      describe(const Worst &w) const
      {
        const auto        &p = sim.particles();
        std::ostringstream m;
        m << "particle " << p.id[w.index] << " at (";
        for (int d = 0; d < dim; ++d)
          m << (d ? ", " : "") << p.position[w.index][d];
        m << ") m, speed " << norm(p.velocity[w.index]) << " m/s, "
          << 1e3 * w.depth << " mm "
          << (w.outside ? "outside the domain" : "inside a wall");
        return m.str();
      }

    private:
      const sph::Simulation<dim>              &sim;
      const std::string                        file;
      std::unique_ptr<sph::SceneGeometry<dim>> geometry;
      sph::Vec<dim>                            lo, hi;
    };

    /// (time, file) records as a StateArchive entry pair under @p name.
    void
    put_records(StateArchive                                      &a,
                const std::string                                 &name,
                const std::vector<std::pair<double, std::string>> &records)
    {
      std::vector<double> times;
      std::string         files;
      for (const auto &[t, f] : records)
        {
          times.push_back(t);
          files += f + '\n';
        }
      a.put_reals(name + "/times", std::move(times));
      a.put_text(name + "/files", std::move(files));
    }

    std::vector<std::pair<double, std::string>>
    get_records(const StateArchive &a, const std::string &name)
    {
      const auto        &times = a.reals(name + "/times");
      std::istringstream files(a.text(name + "/files"));
      std::vector<std::pair<double, std::string>> records;
      std::string                                 f;
      for (const double t : times)
        {
          std::getline(files, f);
          records.emplace_back(t, f);
        }
      return records;
    }

    /// A CSV series' rows as one flat array (row-major) and a column count.
    void
    put_rows(StateArchive &a, const std::string &name, const CsvSeries &csv)
    {
      std::vector<double> flat;
      std::size_t         width = 0;
      for (const auto &row : csv.all_rows())
        {
          width = row.size();
          flat.insert(flat.end(), row.begin(), row.end());
        }
      a.put_reals(name + "/rows", std::move(flat));
      a.put_integer(name + "/columns", static_cast<std::int64_t>(width));
    }

    void
    get_rows(const StateArchive &a, const std::string &name, CsvSeries &csv)
    {
      const auto                      &flat  = a.reals(name + "/rows");
      const std::size_t                width = a.integer(name + "/columns");
      std::vector<std::vector<double>> rows;
      for (std::size_t k = 0; width > 0 && k + width <= flat.size(); k += width)
        rows.emplace_back(flat.begin() + k, flat.begin() + k + width);
      csv.restore_rows(std::move(rows));
    }

    /**
     * Call `f(path, number)` for every ParaView file of the series @p stem
     * in @p directory (`stem_NNNNN.vtu`, `.pvtu` and the pieces
     * `stem_NNNNN.RRRR.vtu` of a parallel output).
     */
    template <class F>
    void
    for_each_series_file(const std::string &directory,
                         const std::string &stem,
                         const F           &f)
    {
      const std::regex name(stem + "_([0-9]{5})(\\.[0-9]{4})?\\.p?vtu");
      std::error_code  ec;
      for (const auto &entry :
           std::filesystem::directory_iterator(directory, ec))
        {
          std::smatch       m;
          const std::string file = entry.path().filename().string();
          if (std::regex_match(file, m, name))
            f(entry.path(), static_cast<unsigned int>(std::stoul(m[1].str())));
        }
    }

    /**
     * Remove the ParaView files of @p directory numbered @p first_unused or
     * higher: what a killed run wrote after its checkpoint, which the
     * restarted run writes again (and which would otherwise linger beside
     * the series).
     */
    void
    remove_files_after(const std::string &directory,
                       const std::string &stem,
                       const unsigned int first_unused)
    {
      for_each_series_file(directory,
                           stem,
                           [&](const std::filesystem::path &path,
                               const unsigned int           number) {
                             std::error_code ec;
                             if (number >= first_unused)
                               std::filesystem::remove(path, ec);
                           });
    }

    /**
     * A restart that writes into another directory than the run it
     * continues: copy the ParaView files of @p stem numbered below
     * @p n_written (what the collection already lists, pieces of a
     * parallel output included) from @p from, so that the new directory's
     * series opens on its own. Files already there are kept.
     */
    void
    copy_files_before(const std::string &from,
                      const std::string &to,
                      const std::string &stem,
                      const unsigned int n_written)
    {
      namespace fs = std::filesystem;
      std::error_code ec;
      if (fs::equivalent(from, to, ec))
        return;
      for_each_series_file(
        from, stem, [&](const fs::path &path, const unsigned int number) {
          const fs::path target = fs::path(to) / path.filename();
          if (number < n_written && !fs::exists(target))
            fs::copy_file(path, target);
        });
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
      const double end_time = prm.get_double("End time");
      const double max_step = prm.get_double("Time step");
      prm.leave_subsection();
      prm.enter_subsection("Output");
      const double field_interval      = prm.get_double("Interval");
      const double rest_interval       = prm.get_double("Interval at rest");
      const double probe_interval      = prm.get_double("Probe interval");
      const double checkpoint_interval = prm.get_double("Checkpoint interval");
      const long checkpoint_steps = prm.get_integer("Checkpoint step interval");
      const double checkpoint_wall =
        prm.get_double("Checkpoint wall-clock interval");
      prm.leave_subsection();

      // A restart reads its checkpoint and compares the case before
      // anything is built or written: a different physics is refused with
      // one line (exit 2).
      const bool   restarting = !cl.restart_directory.empty();
      StateArchive restart_state;
      std::string  restart_file;
      if (restarting)
        {
          restart_file = run_checkpoint::find(cl.restart_directory);
          try
            {
              restart_state = read_state_file(restart_file);
              if (!restart_state.contains("run/format") ||
                  restart_state.text("run/format") !=
                    "sphcast run checkpoint 1")
                throw std::runtime_error("not a checkpoint of sphcast run");
            }
          catch (const std::runtime_error &e)
            {
              throw InputError("command line",
                               "--restart " + cl.restart_directory,
                               "cannot read " + restart_file + ": " + e.what(),
                               "a checkpoint written by sphcast run");
            }
          run_checkpoint::check_same_physics(
            restart_state.text("run/parameters"), prm, file, restart_file);
        }
      if (max_step > 0 &&
          (scene.max_time_step <= 0 || max_step < scene.max_time_step))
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
        {
          mould_settings = fem::parse_mould_parameters(prm, file, false);
          check_coupling_settings(coupling_settings,
                                  scene,
                                  mould_settings,
                                  file);
          // The coupling runs the SPH side whole on one process.
          if (dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD) > 1)
            throw InputError(file,
                             "Mould/Enabled",
                             "a coupled run is serial in MPI for now (its "
                             "SPH side uses threads: --threads N)",
                             "one MPI process; `sphcast mould` runs on many");
        }

      sph::Simulation<dim>                         sim(scene);
      std::shared_ptr<sph::HeatPhysicsModule<dim>> heat_module;
      if (heat.enabled)
        {
          heat_module = std::make_shared<sph::HeatPhysicsModule<dim>>(heat);
          // The coupling makes the mould walls ThermalWallType::coupled:
          // it is the only path between melt and mould.
          sim.add_module(heat_module);
        }
      std::unique_ptr<fem::MouldSolver<dim>>            mould;
      std::unique_ptr<coupling::MeltMouldCoupling<dim>> coupler;
      if (with_mould)
        {
          mould   = std::make_unique<fem::MouldSolver<dim>>(mould_settings,
                                                          MPI_COMM_WORLD);
          coupler = std::make_unique<coupling::MeltMouldCoupling<dim>>(
            sim, heat_module, *mould, coupling_settings, &mould_settings);
        }

      if (restarting)
        {
          // The state of another scene is refused like other bad input,
          // before the output directory is touched.
          try
            {
              sim.load_state(restart_state);
              if (mould)
                mould->load_state(restart_state);
              if (coupler)
                coupler->load_state(restart_state);
            }
          catch (const std::exception &e)
            {
              throw InputError("command line",
                               "--restart " + cl.restart_directory,
                               std::string("the checkpoint does not fit this "
                                           "case: ") +
                                 e.what(),
                               "a checkpoint of this case");
            }
        }

      const std::string case_name = prm.get("Case name");
      // A restart continues in the run's directory unless told otherwise.
      const std::string output_dir =
        restarting && cl.output_directory.empty() ?
          run_checkpoint::run_directory_of(restart_file) :
          output_directory(prm, cl);
      RunOutput out(output_dir, case_name, restarting);
      out.write_parameters(prm);
      const std::string checkpoint_file =
        run_checkpoint::file_in(out.directory());
      if (restarting)
        {
          std::ostringstream m;
          m << "sphcast run " << file << ": restart from " << restart_file
            << " at t = " << sim.time() << " s, step " << sim.n_steps()
            << "; output continues in " << out.directory();
          out.log(m.str());
        }
      else
        {
          std::ostringstream s;
          s << "sphcast run " << file << ": " << dim << "D, "
            << sim.n_fluid_particles() << " fluid of "
            << sim.particles().n_particles()
            << " particles, dp = " << sim.particle_spacing()
            << " m, h = " << sim.smoothing_length()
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
      auto                                        casting_fields = [&]() {
        std::vector<typename ParticleOutput<dim>::Field> f;
        if (!heat_module || !heat.solidification.enabled)
          return f;
        const auto &co = heat_module->solver().casting_outputs();
        const auto &p = sim.particles();
        f.emplace_back("solidification_time_s",
                       std::vector<double>(p.n_particles()));
        f.emplace_back("niyama", std::vector<double>(p.n_particles()));
        f.emplace_back("cooling_rate_K_per_s",
                       std::vector<double>(p.n_particles()));
        const double nan = std::numeric_limits<double>::quiet_NaN();
        for (std::size_t i = 0; i < p.n_particles(); ++i)
          {
            // Records exist only for ids the thermal solver has seen: walls
            // and the inlet buffer of a cavity that starts empty have none.
            if (p.id[i] >= co.n_records())
              {
                f[0].second[i] = f[1].second[i] = f[2].second[i] = nan;
                continue;
              }
            const auto &r = co.record(p.id[i]);
            f[0].second[i] = r.local_solidification_time();
            f[1].second[i] = r.niyama;
            f[2].second[i] = r.cooling_rate;
          }
        return f;
      };
      double last_field_time = -1.;
      auto   write_fields    = [&]() {
        if (sim.time() == last_field_time)
          return;
        SectionTimer::Scope timer("output");
        last_field_time = sim.time();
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
      if (!restarting)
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
      // One row per instant: the final row is not repeated when the last
      // step landed on an output time.
      double last_ledger_time = -1.;
      auto   add_ledger_row   = [&](const sph::Diagnostics &d) {
        if (sim.time() == last_ledger_time)
          return;
        last_ledger_time = sim.time();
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
      sph::Diagnostics initial = sim.diagnostics();
      if (!restarting)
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
      const double nan              = std::numeric_limits<double>::quiet_NaN();
      double       time_fully_solid = nan;
      double       time_first_solid = nan;
      double       max_solid        = 0.;
      // Peaks: per probe, and over the cavity wall (the interface points).
      // With the melt the only heat source, the maximum principle puts the
      // mould's hottest point on that wall, so the interface maximum stands
      // for the maximum over the field (to within the FE interpolation).
      std::vector<double> peak_probe;
      double              peak_wall = -std::numeric_limits<double>::infinity();
      double              peak_wall_time    = nan;
      double              last_step_error   = 0.;
      double              last_thermal_time = -1.;
      auto                add_thermal_rows  = [&]() {
        if (sim.time() == last_thermal_time)
          return;
        last_thermal_time = sim.time();
        if (thermal_csv)
          {
            const auto  &l = heat_module->solver().ledger();
            const double f =
              heat_module->solver().mean_solid_fraction(sim.particles());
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
            const auto          T = mould->probe_temperatures();
            peak_probe.resize(T.size(),
                              -std::numeric_limits<double>::infinity());
            for (std::size_t k = 0; k < T.size(); ++k)
              {
                row.push_back(T[k] - 273.15);
                peak_probe[k] = std::max(peak_probe[k], T[k] - 273.15);
              }
            probe_csv->add_row(row);
          }
        if (mould)
          for (const double T : mould->interface_temperatures())
            if (T - 273.15 > peak_wall)
              {
                peak_wall      = T - 273.15;
                peak_wall_time = sim.time();
              }
      };
      if (!restarting)
        add_thermal_rows();

      // Solidification milestones, from the particles (cheap: one pass).
      // Melt is fluid or frozen; the inlet buffer has not been poured yet.
      auto track_solidification = [&]() {
        if (!heat_module || !heat.solidification.enabled)
          return;
        const auto &p      = sim.particles();
        double      f_max  = 0.;
        std::size_t n_melt = 0;
        for (std::size_t i = 0; i < p.n_particles(); ++i)
          if (p.kind[i] == sph::ParticleKind::fluid ||
              p.kind[i] == sph::ParticleKind::frozen)
            {
              f_max = std::max(f_max, p.solid_fraction[i]);
              ++n_melt;
            }
        max_solid = std::max(max_solid, f_max);
        if (f_max > 0. && std::isnan(time_first_solid))
          time_first_solid = sim.time();
        if (n_melt > 0 && std::isnan(time_fully_solid) &&
            heat_module->solver().mean_solid_fraction(p) >= 1. - 1e-12)
          time_fully_solid = sim.time();
      };

      // The fill time is the first time the fill region is this full: a
      // weakly compressible melt on a disordered lattice never packs the
      // region's lattice capacity exactly.
      constexpr double fill_threshold = 0.99;
      const bool       track_fill     = !sph_box_empty<dim>(scene.fill_region);
      double           fill_time      = nan;
      double           fill_max       = 0.;

      Progress           progress(end_time, case_name, std::cout);
      double             next_field = field_interval;
      double             next_probe = probe_interval;
      std::string        failure;
      bool               non_finite = false;
      LeakInspector<dim> leaks(sim, file);
      std::size_t        n_wall_contact_checks = 0, max_wall_contacts = 0;
      double             deepest_wall_contact = 0.;
      double             max_mass_error       = 0.;
      unsigned long long particle_steps       = 0;

      // Checkpoints. The run's own state (output schedule, series rows,
      // peaks, milestones, counters) goes into the checkpoint beside that of
      // the simulation, mould and coupling, so that a restarted run writes
      // the same rows and summary as one that never stopped.
      double        wall_before          = 0.; // of the runs before a restart
      unsigned long loop_steps           = 0;
      unsigned long last_checkpoint_step = 0;
      double        last_checkpoint_wall = 0.;
      double        last_checkpoint_time = nan;
      // Until this run writes one, a restart's last good checkpoint is the
      // one it started from, which may lie in another run's directory.
      std::string last_checkpoint_file = checkpoint_file;
      auto        save_run_state       = [&](StateArchive &a) {
        a.put_text("run/format", "sphcast run checkpoint 1");
        a.put_text("run/parameters", run_checkpoint::parameter_text(prm));
        {
          std::ostringstream prm_text;
          prm.print_parameters(prm_text, dealii::ParameterHandler::ShortPRM);
          a.put_text("run/parameters_prm", prm_text.str());
        }
        a.put_text("run/case_file", file);
        put_records(a, "run/particle_output", particle_output.collection());
        put_records(a, "run/mould_output", mould_records);
        put_rows(a, "run/csv/ledger", ledger);
        if (thermal_csv)
          put_rows(a, "run/csv/thermal", *thermal_csv);
        if (probe_csv)
          put_rows(a, "run/csv/mould_probes", *probe_csv);
        a.put_reals("run/schedule",
                    {last_field_time,
                     last_ledger_time,
                     last_thermal_time,
                     next_field,
                     next_probe});
        a.put_reals("run/initial_mechanical_energy",
                    {initial.kinetic_energy,
                     initial.potential_energy,
                     initial.elastic_energy});
        a.put_reals("run/milestones",
                    {time_fully_solid,
                     time_first_solid,
                     max_solid,
                     peak_wall,
                     peak_wall_time,
                     last_step_error,
                     fill_time,
                     fill_max,
                     deepest_wall_contact,
                     max_mass_error});
        a.put_reals("run/peak_probe", peak_probe);
        a.put_integers("run/counters",
                       {static_cast<std::int64_t>(n_wall_contact_checks),
                        static_cast<std::int64_t>(max_wall_contacts),
                        static_cast<std::int64_t>(particle_steps),
                        static_cast<std::int64_t>(loop_steps)});
        // Not state proper: the wall time that a restart adds up.
        a.put_real("run/wall_time_s", wall_before + progress.elapsed());
      };
      auto load_run_state = [&](const StateArchive &a) {
        particle_output.restore_collection(
          get_records(a, "run/particle_output"));
        mould_records = get_records(a, "run/mould_output");
        if (mould)
          write_file_atomically(out.path("mould.pvd"), [&](std::ostream &o) {
            dealii::DataOutBase::write_pvd_record(o, mould_records);
          });
        remove_files_after(out.directory(),
                           "particles",
                           particle_output.n_outputs());
        remove_files_after(out.directory(),
                           "mould",
                           static_cast<unsigned>(mould_records.size()));
        const std::string saved_in =
          run_checkpoint::run_directory_of(restart_file);
        copy_files_before(saved_in,
                          out.directory(),
                          "particles",
                          particle_output.n_outputs());
        copy_files_before(saved_in,
                          out.directory(),
                          "mould",
                          static_cast<unsigned>(mould_records.size()));
        get_rows(a, "run/csv/ledger", ledger);
        if (thermal_csv)
          get_rows(a, "run/csv/thermal", *thermal_csv);
        if (probe_csv)
          get_rows(a, "run/csv/mould_probes", *probe_csv);
        const auto &schedule     = a.reals("run/schedule");
        last_field_time          = schedule.at(0);
        last_ledger_time         = schedule.at(1);
        last_thermal_time        = schedule.at(2);
        next_field               = schedule.at(3);
        next_probe               = schedule.at(4);
        const auto &e0           = a.reals("run/initial_mechanical_energy");
        initial.kinetic_energy   = e0.at(0);
        initial.potential_energy = e0.at(1);
        initial.elastic_energy   = e0.at(2);
        const auto &m            = a.reals("run/milestones");
        time_fully_solid         = m.at(0);
        time_first_solid         = m.at(1);
        max_solid                = m.at(2);
        peak_wall                = m.at(3);
        peak_wall_time           = m.at(4);
        last_step_error          = m.at(5);
        fill_time                = m.at(6);
        fill_max                 = m.at(7);
        deepest_wall_contact     = m.at(8);
        max_mass_error           = m.at(9);
        peak_probe               = a.reals("run/peak_probe");
        const auto &c            = a.integers("run/counters");
        n_wall_contact_checks    = static_cast<std::size_t>(c.at(0));
        max_wall_contacts        = static_cast<std::size_t>(c.at(1));
        particle_steps           = static_cast<unsigned long long>(c.at(2));
        loop_steps               = static_cast<unsigned long>(c.at(3));
        wall_before              = a.real("run/wall_time_s");
        // The series as they stood at the checkpoint: rows a killed run
        // wrote after it vanish now.
        out.flush_csv();
      };
      auto write_checkpoint = [&]() {
        std::filesystem::create_directories(
          run_checkpoint::directory_in(out.directory()));
        StateArchive a;
        sim.save_state(a);
        if (mould)
          mould->save_state(a);
        if (coupler)
          coupler->save_state(a);
        save_run_state(a);
        write_state_file(checkpoint_file, a);
        last_checkpoint_file = checkpoint_file;
        last_checkpoint_time = sim.time();
        last_checkpoint_step = loop_steps;
        last_checkpoint_wall = progress.elapsed();
      };
      if (restarting)
        {
          load_run_state(restart_state);
          last_checkpoint_file = restart_file;
          last_checkpoint_time = sim.time();
          last_checkpoint_step = loop_steps;
          restart_state.clear();
        }
      // Simulated-time checkpoints fall on multiples of the interval.
      double next_checkpoint =
        checkpoint_interval > 0. ?
          checkpoint_interval *
            (std::floor(sim.time() / checkpoint_interval + 1e-9) + 1.) :
          std::numeric_limits<double>::infinity();
      // The profile covers the time loop: what no section of the SPH step,
      // the coupling, the FEM or the output claims (health checks, ledger
      // rows in memory, progress) is "run_other".
      SectionTimer::reset();
      SectionTimer::Scope loop_timer("run_other");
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
          particle_steps +=
            (sim.n_steps() - steps_before) * sim.particles().n_particles();
          progress.update(sim.time(), sim.n_steps());

          // Health check after every step (every coupling step, i.e. every
          // K SPH steps, with a mould): one pass over the particles, a few
          // per cent of a step. A NaN or a leaked particle stops the run
          // here, with the particle named, before it spreads into output.
          const sph::Diagnostics d = sim.diagnostics();
          if (d.mass_injected > 0)
            max_mass_error = std::max(max_mass_error,
                                      std::abs(d.mass_injected - d.mass_inside -
                                               d.mass_removed) /
                                        d.mass_injected);
          {
            const std::string bad = first_non_finite(sim.particles());
            if (!bad.empty())
              {
                std::ostringstream m;
                m << "step " << sim.n_steps() << ", t = " << sim.time()
                  << " s: non-finite state: " << bad;
                failure    = m.str();
                non_finite = true;
              }
            else if (d.n_leaked > 0)
              {
                const auto w = leaks.find();
                if (w.outside || w.depth > sim.particle_spacing())
                  {
                    std::ostringstream m;
                    m << "step " << sim.n_steps() << ", t = " << sim.time()
                      << " s: a fluid particle left the mould: "
                      << leaks.describe(w) << " (" << d.n_leaked
                      << " fluid particle(s) more than half a spacing "
                         "behind a wall or outside the domain)";
                    failure = m.str();
                  }
                else if (w.depth == 0.)
                  {
                    std::ostringstream m;
                    m << "step " << sim.n_steps() << ", t = " << sim.time()
                      << " s: " << d.n_leaked
                      << " fluid particle(s) left the mould (not located)";
                    failure = m.str();
                  }
                else
                  {
                    // In the first wall row, not through it: counted.
                    if (n_wall_contact_checks == 0)
                      {
                        std::ostringstream m;
                        m << "step " << sim.n_steps() << ", t = " << sim.time()
                          << " s: warning: a fluid particle entered the first "
                             "wall row (not through it; the run goes on): "
                          << leaks.describe(w);
                        out.log(m.str());
                      }
                    ++n_wall_contact_checks;
                    max_wall_contacts =
                      std::max<std::size_t>(max_wall_contacts, d.n_leaked);
                    deepest_wall_contact =
                      std::max(deepest_wall_contact, w.depth);
                  }
              }
          }
          if (!failure.empty())
            {
              add_ledger_row(d);
              break;
            }
          if (track_fill)
            {
              fill_max = std::max(fill_max, d.fill_fraction);
              if (std::isnan(fill_time) && d.fill_fraction >= fill_threshold)
                {
                  fill_time = sim.time();
                  std::ostringstream m;
                  m << "t = " << sim.time() << " s: the fill region is "
                    << fill_threshold * 100 << " % full (fill time)";
                  out.log(m.str());
                }
            }
          track_solidification();

          const bool probe_now = sim.time() >= next_probe - 1e-15;
          const bool field_now =
            field_interval > 0 && sim.time() >= next_field - 1e-15;
          if (probe_now || field_now)
            {
              SectionTimer::Scope timer("output");
              add_ledger_row(d);
              add_thermal_rows();
              while (next_probe <= sim.time())
                next_probe += probe_interval > 0 ? probe_interval : 1e300;
            }
          if (field_now)
            {
              write_fields();
              out.flush_csv();
              // Past Flow/End time the melt rests and changes slowly.
              const double interval = rest_interval > 0. &&
                                          scene.flow_end_time > 0. &&
                                          sim.time() >= scene.flow_end_time ?
                                        rest_interval :
                                        field_interval;
              while (next_field <= sim.time())
                next_field += interval;
            }

          ++loop_steps;
          const bool checkpoint_now =
            sim.time() >= next_checkpoint * (1. - 1e-12) ||
            (checkpoint_steps > 0 &&
             loop_steps - last_checkpoint_step >=
               static_cast<unsigned long>(checkpoint_steps)) ||
            (checkpoint_wall > 0. &&
             progress.elapsed() - last_checkpoint_wall >= checkpoint_wall);
          // The last step's checkpoint is the final one, below.
          if (checkpoint_now && sim.time() < end_time * (1. - 1e-12))
            {
              write_checkpoint();
              while (next_checkpoint <= sim.time() * (1. + 1e-12))
                next_checkpoint += checkpoint_interval;
            }
        }
      // The final checkpoint holds the state before the final output rows,
      // as one inside the loop does: a restart from it with a later End
      // time continues as the longer run would have. A failed run keeps the
      // last good one (its own state is what failed).
      if (failure.empty())
        write_checkpoint();
      else
        failure += std::isnan(last_checkpoint_time) ?
                     std::string("; no checkpoint was written") :
                     "; the last good checkpoint is " + last_checkpoint_file +
                       " (t = " + std::to_string(last_checkpoint_time) +
                       " s; continue with --restart " +
                       run_checkpoint::run_directory_of(last_checkpoint_file) +
                       ")";
      progress.finish(sim.time(), sim.n_steps());
      loop_timer.switch_to(SectionTimer::section("output"));
      if (!non_finite)
        {
          // The last state (also of a leak: where the particle went is the
          // diagnostic ParaView shows).
          if (failure.empty())
            add_ledger_row(sim.diagnostics());
          add_thermal_rows();
          write_fields();
        }
      out.flush_csv();

      const sph::Diagnostics d    = sim.diagnostics();
      const double           wall = wall_before + progress.elapsed();
      auto                  &s    = out.summary();
      s["dim"]                    = dim;
      s["status"]                 = failure.empty() ? "completed" : "failed";
      if (!failure.empty())
        s["failure"] = failure;
      s["end_time_s"]                = sim.time();
      s["steps"]                     = sim.n_steps();
      s["wall_time_s"]               = wall;
      s["particles"]                 = sim.particles().n_particles();
      s["fluid_particles"]           = sim.n_fluid_particles();
      s["mould_dofs"]                = mould ? mould->n_dofs() : 0ul;
      s["particle_steps_per_second"] = wall > 0 ? particle_steps / wall : 0.;
      s["peak_memory_bytes"]         = peak_memory_bytes();
      s["profile"]                   = run_profile_json();
      s["bytes_per_particle"]        = sim.bytes_per_particle();
      if (coupler && coupling_settings.scheme ==
                       coupling::CouplingScheme::implicit_fixed_point)
        {
          const unsigned n         = coupler->ledger().n_steps();
          s["coupling_iterations"] = {
            {"total", coupler->total_iterations()},
            {"max_per_step", coupler->max_iterations_per_step()},
            {"mean_per_step",
             n > 0 ? static_cast<double>(coupler->total_iterations()) / n : 0.},
            {"unconverged_steps", coupler->n_unconverged_steps()}};
        }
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
          const auto &l                      = heat_module->solver().ledger();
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
      auto number_or_null = [](const double v) {
        return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
      };
      if (heat_module && heat.solidification.enabled)
        {
          s["solidification_start_s"] = number_or_null(time_first_solid);
          s["solid_fraction_max"]     = max_solid;
        }
      if (track_fill)
        {
          s["fill_time_s"]         = number_or_null(fill_time);
          s["fill_time_threshold"] = fill_threshold;
          s["fill_fraction_max"]   = fill_max;
        }
      s["wall_contacts"] = {{"checks_with_contact", n_wall_contact_checks},
                            {"max_particles", max_wall_contacts},
                            {"deepest_m", deepest_wall_contact}};
      s["health_check_interval_steps"] =
        coupler ? coupling_settings.sph_steps_per_coupling_step : 1u;
      if (mould)
        {
          s["mould_cells"]         = mould->n_cells();
          double         peak      = -std::numeric_limits<double>::infinity();
          nlohmann::json per_probe = nlohmann::json::object();
          const auto     names     = mould->probe_names();
          for (std::size_t k = 0; k < peak_probe.size() && k < names.size();
               ++k)
            {
              per_probe[names[k]] = number_or_null(peak_probe[k]);
              peak                = std::max(peak, peak_probe[k]);
            }
          s["peak_mould_probe_temperature_C"]  = number_or_null(peak);
          s["peak_mould_probe_temperatures_C"] = per_probe;
          s["peak_mould_wall_temperature_C"]   = number_or_null(peak_wall);
          s["peak_mould_wall_time_s"]          = number_or_null(peak_wall_time);
        }
      s["mass_balance_relative_error"] = max_mass_error;
      s["mass_ledger_kg"]              = {{"injected", d.mass_injected},
                                          {"inside", d.mass_inside},
                                          {"removed", d.mass_removed}};
      s["mechanical_energy_J"]         = {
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

      {
        // The figures of the run, in the log too (summary.json has them all).
        auto fmt = [](const nlohmann::json &v, const char *unit) {
          std::ostringstream t;
          if (v.is_null())
            t << "not reached";
          else
            t << v.get<double>() << unit;
          return t.str();
        };
        std::ostringstream m;
        m << "summary: " << sim.particles().n_particles() << " particles ("
          << sim.n_fluid_particles() << " fluid), " << sim.n_steps()
          << " steps, wall time " << wall << " s";
        if (track_fill)
          m << "\n  fill time (fill fraction >= " << fill_threshold
            << "): " << fmt(s["fill_time_s"], " s") << ", final fill fraction "
            << d.fill_fraction << ", largest " << fill_max;
        if (s.contains("solidification_start_s"))
          m << "\n  solidification: first solid "
            << fmt(s["solidification_start_s"], " s") << ", fully solid "
            << fmt(s["time_to_full_solidification_s"], " s")
            << ", mean solid fraction "
            << s["mean_solid_fraction"].get<double>() << ", largest "
            << max_solid;
        if (!s["energy_balance_relative_error"].is_null())
          m << "\n  energy ledger: largest relative error per "
            << (coupler ? "coupling step " : "run ")
            << s["energy_balance_relative_error"].get<double>();
        if (coupler)
          m << " (whole run " << coupler->ledger().run_relative_error()
            << "), heat into the mould " << coupler->interface_heat() << " J";
        m << "\n  mass ledger: injected " << d.mass_injected << " kg, inside "
          << d.mass_inside << " kg, removed " << d.mass_removed
          << " kg, largest relative error " << max_mass_error;
        if (mould)
          {
            m << "\n  peak mould temperatures: cavity wall "
              << fmt(s["peak_mould_wall_temperature_C"], " °C");
            for (const auto &[name, T] :
                 s["peak_mould_probe_temperatures_C"].items())
              m << ", " << name << " " << fmt(T, " °C");
          }
        out.log(m.str());
      }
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
    dealii::ParameterHandler prm;
    const std::string        file = read_case(prm, cl, CaseKind::run);
    if (prm.get_integer("Dimension") == 2)
      return run_scene<2>(prm, cl, file);
    return run_scene<3>(prm, cl, file);
  }
} // namespace sphcast
