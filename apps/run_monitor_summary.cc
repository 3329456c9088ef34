// RunMonitor's summary: summary.json and the summary in the log, from the
// milestones, peaks and ledgers the monitor kept over the run.
#include "benchmarks.h"
#include "run_monitor.h"

#include <cmath>
#include <limits>
#include <sphcast/common/progress.h>
#include <sphcast/common/units.h>
#include <sstream>

namespace sphcast
{
  using run_monitor_detail::fill_threshold;
  using run_monitor_detail::number_or_null;

  template <int dim>
  void
  RunMonitor<dim>::summarise_energy(nlohmann::json &s) const
  {
    const auto *coupler = problem.coupling();
    if (coupler)
      s["coupling_step_control"] = {
        {"sub_steps",
         problem.coupling_settings().sph_steps_per_coupling_step > 0 ?
           std::string("fixed") :
           std::string("auto")},
        {"coupling_steps", coupler->ledger().n_steps()},
        {"implicit_steps", coupler->n_implicit_steps()},
        {"redone_steps", coupler->n_rejected_steps()},
        {"next_sub_steps", coupler->n_sub_steps()},
        {"last_error_estimate", coupler->last_error_estimate()},
        {"last_stiffness", coupler->last_stiffness()},
        {"delta_T_K", coupler->reference_temperature_difference()}};
    if (const auto heat = problem.heat_module();
        heat && heat->implicit_at_rest())
      {
        const auto &c            = heat->solver().implicit_step_control();
        s["thermal_integration"] = {
          {"at_rest", std::string("implicit")},
          {"implicit_steps", c.n_steps()},
          {"newton_iterations", c.n_newton_iterations()},
          {"krylov_iterations", c.n_linear_iterations()},
          {"unconverged_steps", c.n_unconverged_steps()},
          {"tolerance_K", c.tolerance()},
          {"last_error_estimate_K", c.last_error()}};
      }
    if (coupler && coupler->n_implicit_steps() > 0)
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
        const auto &l                      = coupler->ledger();
        s["energy_balance_relative_error"] = l.max_step_relative_error();
        s["energy_ledger_J"] = {{"melt_change", l.melt_energy_change()},
                                {"mould_change", l.mould_energy_change()},
                                {"outer_loss", l.outer_heat_loss()},
                                {"interface_heat", coupler->interface_heat()},
                                {"run_relative_error", l.run_relative_error()},
                                {"max_step_relative_error",
                                 l.max_step_relative_error()}};
      }
    else if (problem.heat_module())
      {
        const auto &l = problem.heat_module()->solver().ledger();
        s["energy_balance_relative_error"] = std::abs(l.relative_imbalance());
        s["energy_ledger_J"] = {{"initial_content", l.initial_content},
                                {"content", l.content},
                                {"heat_to_walls", l.heat_to_walls},
                                {"net_inflow", l.net_inflow}};
      }
    else
      s["energy_balance_relative_error"] = nullptr;
  }



  template <int dim>
  void
  RunMonitor<dim>::summarise_casting(nlohmann::json &s) const
  {
    if (const auto &heat = problem.heat_module())
      {
        s["mean_solid_fraction"] =
          heat->solver().mean_solid_fraction(sim.particles());
        s["time_to_full_solidification_s"] = std::isnan(time_fully_solid) ?
                                               nlohmann::json(nullptr) :
                                               nlohmann::json(time_fully_solid);
        s["frozen_particles"]              = heat->solver().n_frozen();
      }
    if (with_solidification)
      {
        s["solidification_start_s"] = number_or_null(time_first_solid);
        s["solid_fraction_max"]     = max_solid;
        // The hot spot: the melt that became solid last, where shrinkage
        // porosity forms unless a riser feeds it.
        const auto &co   = problem.heat_module()->solver().casting_outputs();
        const auto &p    = sim.particles();
        double      last = -1.;
        std::size_t at   = p.n_particles();
        for (std::size_t i = 0; i < p.n_particles(); ++i)
          if ((p.kind[i] == sph::ParticleKind::fluid ||
               p.kind[i] == sph::ParticleKind::frozen) &&
              p.id[i] < co.n_records() && co.record(p.id[i]).solid_time > last)
            {
              last = co.record(p.id[i]).solid_time;
              at   = i;
            }
        if (at < p.n_particles())
          {
            std::vector<double> x(p.position[at].x.begin(),
                                  p.position[at].x.end());
            s["last_to_freeze"] = {
              {"solid_time_s", last},
              {"position_m", x},
              {"local_solidification_time_s",
               co.record(p.id[at]).local_solidification_time()}};
          }
        else
          s["last_to_freeze"] = nullptr;
      }
    if (with_fill)
      {
        s["fill_time_s"]         = number_or_null(fill_time);
        s["fill_time_threshold"] = fill_threshold;
        s["fill_fraction_max"]   = fill_max;
        // The fill sequence's last site: where the last melt arrived
        // (vents and overflows belong there), and the sites never reached.
        const auto  seq   = sim.fill_sequence();
        double      last  = -1.;
        std::size_t at    = seq.time.size();
        std::size_t empty = 0;
        for (std::size_t k = 0; k < seq.time.size(); ++k)
          if (std::isnan(seq.time[k]))
            ++empty;
          else if (seq.time[k] > last)
            {
              last = seq.time[k];
              at   = k;
            }
        if (at < seq.time.size())
          s["last_to_fill"] = {{"time_s", last},
                               {"position_m",
                                std::vector<double>(seq.position[at].x.begin(),
                                                    seq.position[at].x.end())},
                               {"sites_never_filled", empty}};
        else
          s["last_to_fill"] = nullptr;
      }
    if (const auto *history = sim.free_surface_history())
      {
        // Where fronts met (entrapped air, oxide folded in) and the
        // coldest meeting (the likeliest cold shut); the longest a melt
        // particle lay at the free surface (the oldest oxide skin).
        const double  none         = std::numeric_limits<double>::quiet_NaN();
        double        exposure_max = 0., first = none, coldest_T = none;
        std::uint64_t coldest = history->n_records();
        std::size_t   n_met   = 0;
        for (std::uint64_t id = 0; id < history->n_records(); ++id)
          {
            const auto &r = history->record(id);
            exposure_max  = std::max(exposure_max, r.exposure);
            if (std::isnan(r.meeting_time))
              continue;
            ++n_met;
            if (!(first <= r.meeting_time))
              first = r.meeting_time;
            if (!std::isnan(r.meeting_temperature) &&
                !(coldest_T <= r.meeting_temperature))
              {
                coldest_T = r.meeting_temperature;
                coldest   = id;
              }
          }
        nlohmann::json meetings = {{"particles", n_met},
                                   {"first_time_s", number_or_null(first)},
                                   {"coldest", nullptr}};
        if (coldest < history->n_records())
          {
            const auto &r       = history->record(coldest);
            meetings["coldest"] = {
              {"time_s", r.meeting_time},
              {"position_m",
               std::vector<double>(r.meeting_position.x.begin(),
                                   r.meeting_position.x.end())},
              {"temperature_C", kelvin_to_celsius(r.meeting_temperature)},
              {"solid_fraction", number_or_null(r.meeting_solid_fraction)}};
          }
        s["front_meetings"]         = meetings;
        s["surface_exposure_max_s"] = exposure_max;
      }
    s["wall_contacts"] = {{"checks_with_contact", n_wall_contact_checks},
                          {"max_particles", max_wall_contacts},
                          {"deepest_m", deepest_wall_contact}};
    // The health check runs after every coupling step: at most K SPH
    // steps apart, the bound on K or, without one, the largest K taken.
    s["health_check_interval_steps"] =
      !problem.coupling() ?
        1u :
      problem.coupling_settings().sub_steps_at_most() > 0 ?
        problem.coupling_settings().sub_steps_at_most() :
        std::max(1u, problem.coupling()->max_sub_steps_taken());
  }



  template <int dim>
  void
  RunMonitor<dim>::summarise_mould(nlohmann::json &s) const
  {
    const fem::MouldSolver<dim> *mould = problem.mould();
    if (!mould)
      return;
    s["mould_cells"]         = mould->n_cells();
    double         peak      = -std::numeric_limits<double>::infinity();
    nlohmann::json per_probe = nlohmann::json::object();
    const auto     names     = mould->probe_names();
    for (std::size_t k = 0; k < peak_probe.size() && k < names.size(); ++k)
      {
        per_probe[names[k]] = number_or_null(peak_probe[k]);
        peak                = std::max(peak, peak_probe[k]);
      }
    s["peak_mould_probe_temperature_C"]  = number_or_null(peak);
    s["peak_mould_probe_temperatures_C"] = per_probe;
    s["peak_mould_wall_temperature_C"]   = number_or_null(peak_wall);
    s["peak_mould_wall_time_s"]          = number_or_null(peak_wall_time);
  }



  template <int dim>
  void
  RunMonitor<dim>::write_summary(const double wall)
  {
    const sph::Diagnostics d     = sim.diagnostics();
    const auto            *mould = problem.mould();
    auto                  &s     = out.summary();
    s["dim"]                     = dim;
    s["status"] = failure_text.empty() ? "completed" : "failed";
    if (!failure_text.empty())
      s["failure"] = failure_text;
    s["end_time_s"]                = sim.time();
    s["steps"]                     = sim.n_steps();
    s["wall_time_s"]               = wall;
    s["particles"]                 = sim.particles().n_particles();
    s["fluid_particles"]           = sim.n_fluid_particles();
    s["mould_dofs"]                = mould ? mould->n_dofs() : 0ul;
    s["particle_steps_per_second"] = wall > 0 ? particle_steps / wall : 0.;
    s["peak_memory_bytes"]         = peak_memory_bytes();
    s["profile"]                   = run_profile_json();
    // Time to solution by phase (docs/performance.md, time to solution).
    s["profile"]["phases"]  = {{"flow_wall_s", wall_flow},
                               {"rest_wall_s", wall_rest},
                               {"wall_at_fill_s", number_or_null(wall_at_fill)},
                               {"wall_at_fully_solid_s",
                                number_or_null(wall_at_fully_solid)}};
    s["bytes_per_particle"] = sim.bytes_per_particle();
    summarise_energy(s);
    summarise_casting(s);
    summarise_mould(s);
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
      probes[names[i]] = number_or_null(times[i]);
    s["probe_arrival_times_s"] = probes;
    if (!s.contains("errors"))
      s["errors"] = nlohmann::json::object();
    out.write_summary();
    log_summary(s, wall);
  }



  template <int dim>
  void
  RunMonitor<dim>::log_summary(const nlohmann::json &s, const double wall)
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
    const sph::Diagnostics d       = sim.diagnostics();
    const auto            *coupler = problem.coupling();
    std::ostringstream     m;
    m << "summary: " << sim.particles().n_particles() << " particles ("
      << sim.n_fluid_particles() << " fluid), " << sim.n_steps()
      << " steps, wall time " << wall << " s";
    if (with_fill)
      m << "\n  fill time (fill fraction >= " << fill_threshold
        << "): " << fmt(s["fill_time_s"], " s") << ", final fill fraction "
        << d.fill_fraction << ", largest " << fill_max;
    if (s.contains("solidification_start_s"))
      m << "\n  solidification: first solid "
        << fmt(s["solidification_start_s"], " s") << ", fully solid "
        << fmt(s["time_to_full_solidification_s"], " s")
        << ", mean solid fraction " << s["mean_solid_fraction"].get<double>()
        << ", largest " << max_solid;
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
    if (problem.mould())
      {
        m << "\n  peak mould temperatures: cavity wall "
          << fmt(s["peak_mould_wall_temperature_C"], " °C");
        for (const auto &[name, T] :
             s["peak_mould_probe_temperatures_C"].items())
          m << ", " << name << " " << fmt(T, " °C");
      }
    out.log(m.str());
  }

  // Explicit instantiation of the members defined here.
  // clang-format off
#define SPHCAST_INSTANTIATE(dim)                                              \
  template void RunMonitor<dim>::summarise_energy(nlohmann::json &) const;    \
  template void RunMonitor<dim>::summarise_casting(nlohmann::json &) const;   \
  template void RunMonitor<dim>::summarise_mould(nlohmann::json &) const;     \
  template void RunMonitor<dim>::write_summary(const double);                 \
  template void RunMonitor<dim>::log_summary(const nlohmann::json &,          \
                                             const double);
  SPHCAST_INSTANTIATE(2)
  SPHCAST_INSTANTIATE(3)
#undef SPHCAST_INSTANTIATE
  // clang-format on
} // namespace sphcast
