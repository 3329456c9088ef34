// The series, health checks, peaks and milestones of `sphcast run`.
#include "run_monitor.h"

#include <algorithm>
#include <cmath>
#include <deal.II/base/data_out_base.h>
#include <filesystem>
#include <limits>
#include <regex>
#include <sphcast/common/atomic_file.h>
#include <sphcast/common/section_timer.h>
#include <sphcast/common/units.h>
#include <sstream>

namespace sphcast
{
  using run_monitor_detail::fill_threshold;
  using run_monitor_detail::number_or_null;

  namespace
  {
    const double nan = std::numeric_limits<double>::quiet_NaN();

    /// Whether @p b is the empty box (lower == upper in the first dim
    /// coordinates), the settings' "not given".
    template <int dim>
    bool
    box_empty(const sph::Box &b)
    {
      for (int d = 0; d < dim; ++d)
        if (b.upper[d] > b.lower[d])
          return false;
      return true;
    }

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
  } // namespace



  template <int dim>
  RunMonitor<dim>::RunMonitor(const CastingProblem<dim> &problem,
                              RunOutput                 &output,
                              const RunOutputSchedule   &schedule,
                              const std::string         &case_file,
                              const bool                 restarting)
    : problem(problem)
    , sim(problem.simulation())
    , out(output)
    , schedule(schedule)
    , with_solidification(problem.heat_module() &&
                          problem.heat_settings().solidification.enabled)
    , with_fill(!box_empty<dim>(problem.scene_settings().fill_region))
    , particle_output(output.directory(), "particles")
    , leaks(problem.simulation(), case_file)
    , next_field(schedule.field_interval)
    , next_probe(schedule.probe_interval)
    , time_fully_solid(nan)
    , time_first_solid(nan)
    , peak_wall(-std::numeric_limits<double>::infinity())
    , peak_wall_time(nan)
    , fill_time(nan)
    , wall_at_fill(nan)
    , wall_at_fully_solid(nan)
    , last_tick(std::chrono::steady_clock::now())
    , last_tick_time(problem.simulation().time())
  {
    if (!restarting)
      write_fields();
    ledger  = &out.csv("ledger",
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
    initial = sim.diagnostics();
    if (!restarting)
      add_ledger_row(initial);

    // Thermal ledger: the melt's energy, what went to walls and mould.
    if (problem.heat_module())
      thermal_csv = &out.csv("thermal",
                             {"time_s",
                              "melt_enthalpy_J",
                              "heat_to_walls_J",
                              "mean_solid_fraction",
                              "heat_into_mould_J",
                              "mould_stored_energy_J",
                              "coupling_step_relative_error"});
    const fem::MouldSolver<dim> *mould = problem.mould();
    if (mould && !mould->probe_names().empty())
      {
        std::vector<std::string> columns{"time_s"};
        for (const auto &n : mould->probe_names())
          columns.push_back(n + "_C");
        probe_csv = &out.csv("mould_probes", columns);
      }
    // The scene's instruments (none: no file, no cost).
    if (sim.has_probes())
      {
        std::vector<std::string> columns{"time_s"};
        for (const auto &c : sim.probe_columns())
          columns.push_back(c);
        instrument_csv = &out.csv("probes", columns);
      }
    if (!restarting)
      add_thermal_rows();
  }



  template <int dim>
  std::vector<typename ParticleOutput<dim>::Field>
  RunMonitor<dim>::casting_fields() const
  {
    std::vector<typename ParticleOutput<dim>::Field> f;
    const auto                                      &p = sim.particles();
    // The fill's indicators (FreeSurfaceHistory): oxide exposure, and
    // where fronts met the time (entrapped air) and the front's
    // temperature (cold shuts). Walls read 0 and NaN.
    if (const auto *history = sim.free_surface_history())
      {
        std::vector<double> exposure(p.n_particles()), meeting(p.n_particles()),
          meeting_T(p.n_particles());
        for (std::size_t i = 0; i < p.n_particles(); ++i)
          {
            const auto &r = history->record(p.id[i]);
            exposure[i]   = r.exposure;
            meeting[i]    = r.meeting_time;
            meeting_T[i]  = kelvin_to_celsius(r.meeting_temperature);
          }
        f.emplace_back("surface_exposure_s", std::move(exposure));
        f.emplace_back("front_meeting_time_s", std::move(meeting));
        if (p.heat_enabled)
          f.emplace_back("front_meeting_temperature_C", std::move(meeting_T));
      }
    if (!with_solidification)
      return f;
    const std::size_t k0 = f.size();
    const auto       &co = problem.heat_module()->solver().casting_outputs();
    f.emplace_back("solidification_time_s",
                   std::vector<double>(p.n_particles()));
    f.emplace_back("niyama", std::vector<double>(p.n_particles()));
    f.emplace_back("cooling_rate_K_per_s",
                   std::vector<double>(p.n_particles()));
    for (std::size_t i = 0; i < p.n_particles(); ++i)
      {
        // Records exist only for ids the thermal solver has seen: walls
        // and the inlet buffer of a cavity that starts empty have none.
        if (p.id[i] >= co.n_records())
          {
            f[k0].second[i] = f[k0 + 1].second[i] = f[k0 + 2].second[i] = nan;
            continue;
          }
        const auto &r       = co.record(p.id[i]);
        f[k0].second[i]     = r.local_solidification_time();
        f[k0 + 1].second[i] = r.niyama;
        f[k0 + 2].second[i] = r.cooling_rate;
      }
    return f;
  }



  template <int dim>
  void
  RunMonitor<dim>::write_mould_collection() const
  {
    write_file_atomically(out.path("mould.pvd"), [&](std::ostream &o) {
      dealii::DataOutBase::write_pvd_record(o, mould_records);
    });
  }



  template <int dim>
  void
  RunMonitor<dim>::write_fields()
  {
    if (sim.time() == last_field_time)
      return;
    SectionTimer::Scope timer("output");
    last_field_time = sim.time();
    particle_output.write(sim.particles(), sim.time(), casting_fields());
    if (const fem::MouldSolver<dim> *mould = problem.mould())
      {
        mould_records.emplace_back(
          sim.time(),
          mould->write_output(out.directory(),
                              static_cast<unsigned>(mould_records.size())));
        write_mould_collection();
      }
  }



  template <int dim>
  void
  RunMonitor<dim>::add_ledger_row(const sph::Diagnostics &d)
  {
    // One row per instant: the final row is not repeated when the last
    // step landed on an output time.
    if (sim.time() == last_ledger_time)
      return;
    last_ledger_time = sim.time();
    ledger->add_row({sim.time(),
                     d.kinetic_energy,
                     d.potential_energy,
                     d.elastic_energy,
                     d.mass_injected,
                     d.mass_inside,
                     d.mass_removed,
                     d.fill_fraction,
                     d.max_density_error,
                     static_cast<double>(d.n_leaked)});
  }



  template <int dim>
  void
  RunMonitor<dim>::add_thermal_rows()
  {
    if (sim.time() == last_thermal_time)
      return;
    last_thermal_time                  = sim.time();
    const fem::MouldSolver<dim> *mould = problem.mould();
    if (thermal_csv)
      {
        const auto  &solver = problem.heat_module()->solver();
        const auto  &l      = solver.ledger();
        const double f      = solver.mean_solid_fraction(sim.particles());
        thermal_csv->add_row(
          {sim.time(),
           l.content,
           l.heat_to_walls,
           f,
           problem.coupling() ? problem.coupling()->interface_heat() : 0.,
           mould ? mould->stored_energy() : 0.,
           last_step_error});
      }
    if (probe_csv)
      {
        std::vector<double> row{sim.time()};
        const auto          T = mould->probe_temperatures();
        peak_probe.resize(T.size(), -std::numeric_limits<double>::infinity());
        for (std::size_t k = 0; k < T.size(); ++k)
          {
            row.push_back(kelvin_to_celsius(T[k]));
            peak_probe[k] = std::max(peak_probe[k], kelvin_to_celsius(T[k]));
          }
        probe_csv->add_row(row);
      }
    if (instrument_csv)
      {
        std::vector<double> row{sim.time()};
        for (const double v : sim.probe_values())
          row.push_back(v);
        instrument_csv->add_row(row);
      }
    // Peaks: per probe, and over the cavity wall (the interface points).
    // With the melt the only heat source, the maximum principle puts the
    // mould's hottest point on that wall, so the interface maximum stands
    // for the maximum over the field (to within the FE interpolation).
    // Per point as well: the die-surface peak map a die caster reads for
    // soldering and heat checking. A refinement that changes the cavity's
    // points starts the map anew.
    if (mould)
      {
        const auto T = mould->interface_temperatures();
        if (wall_peak.size() != T.size())
          {
            wall_peak.assign(T.size(),
                             -std::numeric_limits<double>::infinity());
            wall_peak_time.assign(T.size(),
                                  std::numeric_limits<double>::quiet_NaN());
          }
        for (std::size_t q = 0; q < T.size(); ++q)
          {
            const double c = kelvin_to_celsius(T[q]);
            if (c > wall_peak[q])
              {
                // The first record is the start, not a peak reached.
                if (wall_peak[q] > -std::numeric_limits<double>::infinity())
                  wall_peak_time[q] = sim.time();
                wall_peak[q] = c;
              }
            if (c > peak_wall)
              {
                peak_wall      = c;
                peak_wall_time = sim.time();
              }
          }
      }
  }



  template <int dim>
  void
  RunMonitor<dim>::write_wall_peak_map() const
  {
    const fem::MouldSolver<dim> *mould = problem.mould();
    if (!mould || wall_peak.size() != mould->interface_points().size())
      return;
    std::vector<std::string> columns{"x_m", "y_m"};
    if (dim == 3)
      columns.push_back("z_m");
    for (const char *c : {"peak_temperature_C", "peak_time_s", "heat_J"})
      columns.push_back(c);
    CsvSeries    map(out.directory() + "/mould_wall_peaks.csv", columns);
    const auto  &x    = mould->interface_points();
    const auto  *c    = problem.coupling();
    const double none = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t q = 0; q < x.size(); ++q)
      {
        std::vector<double> row(x[q].begin(), x[q].end());
        row.push_back(wall_peak[q]);
        row.push_back(wall_peak_time[q]);
        row.push_back(c ? c->interface_heat_by_point()[q] : none);
        map.add_row(row);
      }
    map.flush();
  }



  template <int dim>
  void
  RunMonitor<dim>::check_health(const sph::Diagnostics &d)
  {
    const std::string bad = first_non_finite(sim.particles());
    if (!bad.empty())
      {
        std::ostringstream m;
        m << "step " << sim.n_steps() << ", t = " << sim.time()
          << " s: non-finite state: " << bad;
        failure_text = m.str();
        non_finite   = true;
        return;
      }
    if (d.n_leaked == 0)
      return;
    const auto         w = leaks.find();
    std::ostringstream m;
    m << "step " << sim.n_steps() << ", t = " << sim.time() << " s: ";
    if (w.outside || w.depth > sim.particle_spacing())
      {
        m << "a fluid particle left the mould: " << leaks.describe(w) << " ("
          << d.n_leaked
          << " fluid particle(s) more than half a spacing "
             "behind a wall or outside the domain)";
        failure_text = m.str();
      }
    else if (w.depth == 0.)
      {
        m << d.n_leaked << " fluid particle(s) left the mould (not located)";
        failure_text = m.str();
      }
    else
      {
        // In the first wall row, not through it: counted.
        if (n_wall_contact_checks == 0)
          {
            m << "warning: a fluid particle entered the first "
                 "wall row (not through it; the run goes on): "
              << leaks.describe(w);
            out.log(m.str());
          }
        ++n_wall_contact_checks;
        max_wall_contacts =
          std::max<std::size_t>(max_wall_contacts, d.n_leaked);
        deepest_wall_contact = std::max(deepest_wall_contact, w.depth);
      }
  }



  template <int dim>
  void
  RunMonitor<dim>::track_solidification()
  {
    // Melt is fluid or frozen; the inlet buffer has not been poured yet.
    if (!with_solidification)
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
        problem.heat_module()->solver().mean_solid_fraction(p) >= 1. - 1e-12)
      time_fully_solid = sim.time();
  }



  template <int dim>
  void
  RunMonitor<dim>::track_fill(const sph::Diagnostics &d)
  {
    if (!with_fill)
      return;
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



  template <int dim>
  bool
  RunMonitor<dim>::after_step(const unsigned long sph_steps_before)
  {
    if (const auto *coupler = problem.coupling())
      last_step_error = coupler->ledger().n_steps() > 0 ?
                          coupler->ledger().max_step_relative_error() :
                          0.;
    particle_steps +=
      (sim.n_steps() - sph_steps_before) * sim.particles().n_particles();
    track_phase_wall();

    // Health check after every step (every coupling step, i.e. every K SPH
    // steps, with a mould): one pass over the particles, a few per cent of
    // a step. A NaN or a leaked particle stops the run here, with the
    // particle named, before it spreads into output.
    const sph::Diagnostics d = sim.diagnostics();
    if (d.mass_injected > 0)
      max_mass_error =
        std::max(max_mass_error,
                 std::abs(d.mass_injected - d.mass_inside - d.mass_removed) /
                   d.mass_injected);
    check_health(d);
    if (!failure_text.empty())
      {
        add_ledger_row(d);
        return false;
      }
    track_fill(d);
    track_solidification();
    if (std::isnan(wall_at_fill) && !std::isnan(fill_time))
      wall_at_fill = wall_flow + wall_rest;
    if (std::isnan(wall_at_fully_solid) && !std::isnan(time_fully_solid))
      wall_at_fully_solid = wall_flow + wall_rest;

    const bool probe_now = sim.time() >= next_probe - 1e-15;
    const bool field_now =
      schedule.field_interval > 0 && sim.time() >= next_field - 1e-15;
    if (probe_now || field_now)
      {
        SectionTimer::Scope timer("output");
        add_ledger_row(d);
        add_thermal_rows();
        while (next_probe <= sim.time())
          next_probe +=
            schedule.probe_interval > 0 ? schedule.probe_interval : 1e300;
      }
    if (field_now)
      {
        write_fields();
        out.flush_csv();
        // Past Flow/End time the melt rests and changes slowly.
        const double flow_end = problem.scene_settings().flow_end_time;
        const double interval = schedule.rest_interval > 0. && flow_end > 0. &&
                                    sim.time() >= flow_end ?
                                  schedule.rest_interval :
                                  schedule.field_interval;
        while (next_field <= sim.time())
          next_field += interval;
      }
    ++loop_steps;
    return true;
  }



  template <int dim>
  void
  RunMonitor<dim>::track_phase_wall()
  {
    const auto   now = std::chrono::steady_clock::now();
    const double seconds =
      std::chrono::duration<double>(now - last_tick).count();
    if (problem.scene_settings().flow_active_at(last_tick_time))
      wall_flow += seconds;
    else
      wall_rest += seconds;
    last_tick      = now;
    last_tick_time = sim.time();
  }



  template <int dim>
  void
  RunMonitor<dim>::finish()
  {
    if (!non_finite)
      {
        // The last state (also of a leak: where the particle went is the
        // diagnostic ParaView shows).
        if (failure_text.empty())
          add_ledger_row(sim.diagnostics());
        add_thermal_rows();
        write_fields();
      }
    write_wall_peak_map();
    write_fill_sequence();
    write_front_meetings();
    out.flush_csv();
  }



  template <int dim>
  void
  RunMonitor<dim>::write_front_meetings() const
  {
    const auto *history = sim.free_surface_history();
    if (!history)
      return;
    std::vector<std::string> columns{"id", "time_s", "x_m", "y_m"};
    if (dim == 3)
      columns.push_back("z_m");
    for (const char *c :
         {"temperature_C", "solid_fraction", "surface_exposure_s"})
      columns.push_back(c);
    std::vector<std::pair<double, std::uint64_t>> order;
    for (std::uint64_t id = 0; id < history->n_records(); ++id)
      if (!std::isnan(history->record(id).meeting_time))
        order.emplace_back(history->record(id).meeting_time, id);
    std::sort(order.begin(), order.end());
    CsvSeries csv(out.directory() + "/front_meetings.csv", columns);
    for (const auto &[t, id] : order)
      {
        const auto         &r = history->record(id);
        std::vector<double> row{static_cast<double>(id), t};
        for (int d = 0; d < dim; ++d)
          row.push_back(r.meeting_position[d]);
        row.push_back(kelvin_to_celsius(r.meeting_temperature));
        row.push_back(r.meeting_solid_fraction);
        row.push_back(r.meeting_exposure);
        csv.add_row(row);
      }
    csv.flush();
  }



  template <int dim>
  void
  RunMonitor<dim>::write_fill_sequence() const
  {
    if (!with_fill)
      return;
    std::vector<std::string> columns{"x_m", "y_m"};
    if (dim == 3)
      columns.push_back("z_m");
    columns.push_back("fill_time_s");
    CsvSeries  csv(out.directory() + "/fill_sequence.csv", columns);
    const auto seq = sim.fill_sequence();
    for (std::size_t k = 0; k < seq.time.size(); ++k)
      {
        std::vector<double> row(seq.position[k].x.begin(),
                                seq.position[k].x.end());
        row.push_back(seq.time[k]);
        csv.add_row(row);
      }
    csv.flush();
  }



  template <int dim>
  void
  RunMonitor<dim>::add_failure_note(const std::string &note)
  {
    failure_text += note;
  }



  template <int dim>
  void
  RunMonitor<dim>::save_state(StateArchive &a, const double wall_this_run) const
  {
    put_records(a, "run/particle_output", particle_output.collection());
    put_records(a, "run/mould_output", mould_records);
    put_rows(a, "run/csv/ledger", *ledger);
    if (thermal_csv)
      put_rows(a, "run/csv/thermal", *thermal_csv);
    if (probe_csv)
      put_rows(a, "run/csv/mould_probes", *probe_csv);
    if (instrument_csv)
      put_rows(a, "run/csv/probes", *instrument_csv);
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
    a.put_reals("run/wall_peak", wall_peak);
    a.put_reals("run/wall_peak_time", wall_peak_time);
    a.put_integers("run/counters",
                   {static_cast<std::int64_t>(n_wall_contact_checks),
                    static_cast<std::int64_t>(max_wall_contacts),
                    static_cast<std::int64_t>(particle_steps),
                    static_cast<std::int64_t>(loop_steps)});
    // Not state proper: the wall time that a restart adds up.
    a.put_real("run/wall_time_s", wall_before + wall_this_run);
    a.put_reals("run/phase_wall_s",
                {wall_flow, wall_rest, wall_at_fill, wall_at_fully_solid});
  }



  template <int dim>
  void
  RunMonitor<dim>::load_state(const StateArchive &a,
                              const std::string  &saved_in)
  {
    particle_output.restore_collection(get_records(a, "run/particle_output"));
    mould_records = get_records(a, "run/mould_output");
    if (problem.mould())
      write_mould_collection();
    const unsigned int n_mould = static_cast<unsigned>(mould_records.size());
    remove_files_after(out.directory(),
                       "particles",
                       particle_output.n_outputs());
    remove_files_after(out.directory(), "mould", n_mould);
    copy_files_before(saved_in,
                      out.directory(),
                      "particles",
                      particle_output.n_outputs());
    copy_files_before(saved_in, out.directory(), "mould", n_mould);
    get_rows(a, "run/csv/ledger", *ledger);
    if (thermal_csv)
      get_rows(a, "run/csv/thermal", *thermal_csv);
    if (probe_csv)
      get_rows(a, "run/csv/mould_probes", *probe_csv);
    // A checkpoint written before probes.csv existed continues it from the
    // restart on.
    if (instrument_csv && a.contains("run/csv/probes/rows"))
      get_rows(a, "run/csv/probes", *instrument_csv);
    const auto &schedule_state = a.reals("run/schedule");
    last_field_time            = schedule_state.at(0);
    last_ledger_time           = schedule_state.at(1);
    last_thermal_time          = schedule_state.at(2);
    next_field                 = schedule_state.at(3);
    next_probe                 = schedule_state.at(4);
    const auto &e0             = a.reals("run/initial_mechanical_energy");
    initial.kinetic_energy     = e0.at(0);
    initial.potential_energy   = e0.at(1);
    initial.elastic_energy     = e0.at(2);
    const auto &m              = a.reals("run/milestones");
    time_fully_solid           = m.at(0);
    time_first_solid           = m.at(1);
    max_solid                  = m.at(2);
    peak_wall                  = m.at(3);
    peak_wall_time             = m.at(4);
    last_step_error            = m.at(5);
    fill_time                  = m.at(6);
    fill_max                   = m.at(7);
    deepest_wall_contact       = m.at(8);
    max_mass_error             = m.at(9);
    peak_probe                 = a.reals("run/peak_probe");
    wall_peak                  = a.reals("run/wall_peak");
    wall_peak_time             = a.reals("run/wall_peak_time");
    const auto &c              = a.integers("run/counters");
    n_wall_contact_checks      = static_cast<std::size_t>(c.at(0));
    max_wall_contacts          = static_cast<std::size_t>(c.at(1));
    particle_steps             = static_cast<unsigned long long>(c.at(2));
    loop_steps                 = static_cast<unsigned long>(c.at(3));
    wall_before                = a.real("run/wall_time_s");
    // A checkpoint written before the phases were timed starts them now.
    if (a.contains("run/phase_wall_s"))
      {
        const auto &w       = a.reals("run/phase_wall_s");
        wall_flow           = w.at(0);
        wall_rest           = w.at(1);
        wall_at_fill        = w.at(2);
        wall_at_fully_solid = w.at(3);
      }
    last_tick      = std::chrono::steady_clock::now();
    last_tick_time = sim.time();
    // The series as they stood at the checkpoint: rows a killed run wrote
    // after it vanish now.
    out.flush_csv();
  }



  template class RunMonitor<2>;
  template class RunMonitor<3>;
} // namespace sphcast
