#include <algorithm>
#include <cmath>
#include <limits>
#include <sphcast/sph/heat/thermal_solver.h>
#include <sphcast/sph/solidification/solidification_coherency.h>
#include <sphcast/sph/solidification/solidification_viscosity_krieger1959.h>
#include <sphcast/sph/state_io.h>
#include <stdexcept>

namespace sphcast
{
  namespace sph
  {
    namespace
    {
      constexpr std::size_t n_material_indices = 256;

      double
      feeding_end_temperature(const HeatSettings &s)
      {
        const auto &sol = s.solidification;
        return sol.solidus_temperature +
               sol.feeding_end_temperature_fraction *
                 (sol.liquidus_temperature - sol.solidus_temperature);
      }
    } // namespace



    template <int dim>
    ThermalSolver<dim>::ThermalSolver(const HeatSettings &settings,
                                      const double        h,
                                      const ThermalKernel kernel)
      : heat_settings(settings)
      , conduction(h, kernel)
      , melt_model(settings.melt,
                   settings.solidification.enabled ?
                     std::optional<SolidificationSettings>(
                       settings.solidification) :
                     std::nullopt)
      , wall_model(settings.wall.material)
      , material_models(n_material_indices)
      , wall_types(n_material_indices, settings.wall.type)
      , wall_htc(n_material_indices, settings.wall.heat_transfer_coefficient)
      , outputs(feeding_end_temperature(settings))
      , step_control(settings.implicit_tolerance)
    {
      if (!(settings.time_step_factor > 0.))
        throw std::invalid_argument(
          "thermal solver: time step factor must be positive");
      if (settings.wall.type == ThermalWallType::heat_transfer_coefficient &&
          !(settings.wall.heat_transfer_coefficient > 0.))
        throw std::invalid_argument(
          "thermal solver: heat-transfer coefficient must be positive");
    }



    template <int dim>
    void
    ThermalSolver<dim>::set_material(const std::uint8_t   material,
                                     const EnthalpyModel &model)
    {
      material_models[material] = model;
    }



    template <int dim>
    void
    ThermalSolver<dim>::set_wall_type(const std::uint8_t    material,
                                      const ThermalWallType type,
                                      const double          htc)
    {
      if (type == ThermalWallType::heat_transfer_coefficient && !(htc > 0.))
        throw std::invalid_argument(
          "thermal solver: heat-transfer coefficient must be positive");
      wall_types[material] = type;
      wall_htc[material]   = htc;
    }



    template <int dim>
    int
    ThermalSolver<dim>::team_size(const std::size_t n) const
    {
      return static_cast<int>(conduction.team_size(n));
    }



    template <int dim>
    const EnthalpyModel &
    ThermalSolver<dim>::model(const Particles<dim> &particles,
                              const std::size_t     i) const
    {
      const auto &explicit_model = material_models[particles.material[i]];
      if (explicit_model)
        return *explicit_model;
      return particles.kind[i] == ParticleKind::wall ? wall_model : melt_model;
    }



    template <int dim>
    ThermalRole
    ThermalSolver<dim>::role(const Particles<dim> &particles,
                             const std::size_t     i) const
    {
      if (particles.kind[i] != ParticleKind::wall)
        return ThermalRole::active;
      switch (wall_types[particles.material[i]])
        {
          case ThermalWallType::fixed_temperature:
            return ThermalRole::fixed_wall;
          case ThermalWallType::heat_transfer_coefficient:
            return ThermalRole::htc_wall;
          case ThermalWallType::conducting:
            return ThermalRole::active;
          case ThermalWallType::coupled:
            return ThermalRole::coupled_wall;
          default:
            return ThermalRole::adiabatic;
        }
    }



    template <int dim>
    void
    ThermalSolver<dim>::set_temperature(Particles<dim>   &particles,
                                        const std::size_t i,
                                        const double      T) const
    {
      const EnthalpyModel &m = model(particles, i);
      const double         H = m.enthalpy(T);
      particles.enthalpy[i]  = H;
      // Through state() so that T, f_s and H agree exactly as later steps
      // will see them.
      const ThermalState s     = m.state(H);
      particles.temperature[i] = s.temperature;
      if (particles.solidification_enabled)
        particles.solid_fraction[i] = s.solid_fraction;
    }



    template <int dim>
    void
    ThermalSolver<dim>::initialise(Particles<dim> &particles)
    {
      const std::size_t n              = particles.n_particles();
      particles.heat_enabled           = true;
      particles.solidification_enabled = particles.solidification_enabled ||
                                         heat_settings.solidification.enabled;
      particles.enthalpy.resize(n, 0.);
      particles.enthalpy_rate.assign(n, 0.);
      particles.temperature.resize(n, 0.);
      if (particles.solidification_enabled)
        particles.solid_fraction.resize(n, 0.);
      for (std::size_t i = 0; i < n; ++i)
        set_temperature(particles,
                        i,
                        particles.kind[i] == ParticleKind::wall ?
                          heat_settings.wall.temperature :
                          heat_settings.initial_temperature);
      restart_ledger(particles);
    }



    template <int dim>
    double
    ThermalSolver<dim>::content(const Particles<dim> &particles) const
    {
      double sum = 0.;
      for (std::size_t i = 0; i < particles.n_particles(); ++i)
        if (role(particles, i) == ThermalRole::active)
          sum += particles.mass[i] * particles.enthalpy[i];
      return sum;
    }



    template <int dim>
    void
    ThermalSolver<dim>::restart_ledger(const Particles<dim> &particles)
    {
      energy                 = ThermalEnergyLedger();
      energy.initial_content = content(particles);
      energy.content         = energy.initial_content;
      if (heat_settings.solidification.enabled)
        outputs.record_solid_fraction(current_time,
                                      mean_solid_fraction(particles),
                                      true);
    }



    template <int dim>
    void
    ThermalSolver<dim>::initialise_added_particles(Particles<dim>   &particles,
                                                   const std::size_t begin,
                                                   const std::size_t end,
                                                   const double      T)
    {
      const std::size_t n = particles.n_particles();
      particles.enthalpy.resize(n, 0.);
      particles.enthalpy_rate.resize(n, 0.);
      particles.temperature.resize(n, 0.);
      if (particles.solidification_enabled)
        particles.solid_fraction.resize(n, 0.);
      for (std::size_t i = begin; i < end; ++i)
        {
          set_temperature(particles, i, T);
          if (role(particles, i) == ThermalRole::active)
            {
              const double e = particles.mass[i] * particles.enthalpy[i];
              energy.net_inflow += e;
              energy.content += e;
            }
        }
    }



    template <int dim>
    void
    ThermalSolver<dim>::account_removed_energy(const double removed)
    {
      energy.net_inflow -= removed;
      energy.content -= removed;
    }



    template <int dim>
    void
    ThermalSolver<dim>::compute_rates(Particles<dim>      &particles,
                                      const CellList<dim> &cells)
    {
      const std::size_t n = particles.n_particles();
      if (particles.enthalpy.size() != n)
        throw std::logic_error(
          "ThermalSolver::compute_rates: thermal arrays do not match the "
          "particles; call initialise() or initialise_added_particles()");
      roles.resize(n);
      conductivity.resize(n);
      kirchhoff.resize(n);
      const bool track = heat_settings.solidification.enabled;
      want_gradient.assign(track ? n : 0, 0);
      outputs.reserve_ids(particles.next_id);

      const int team = team_size(n);
#pragma omp parallel for num_threads(team) if (team > 1) schedule(static)
      for (std::size_t i = 0; i < n; ++i)
        {
          roles[i] = role(particles, i);
          if (roles[i] != ThermalRole::active)
            continue;
          const EnthalpyModel &m = model(particles, i);
          const double         f_s =
            particles.solidification_enabled ? particles.solid_fraction[i] : 0.;
          conductivity[i] = m.conductivity({particles.temperature[i], f_s});
          kirchhoff[i] =
            m.properties().conductivity.integral(particles.temperature[i]);
          if (track && m.solidifies() &&
              outputs.wants_gradient(particles.id[i]))
            want_gradient[i] = 1;
        }

      conduction.compute(particles,
                         cells,
                         roles,
                         conductivity,
                         kirchhoff,
                         wall_htc,
                         want_gradient,
                         heat_rate,
                         wall_heat,
                         gradient,
                         any_coupled_wall() ? &coupled_pairs : nullptr);

      double to_walls = 0.;
      for (std::size_t i = 0; i < n; ++i)
        {
          particles.enthalpy_rate[i] = roles[i] == ThermalRole::active ?
                                         heat_rate[i] / particles.mass[i] :
                                         0.;
          to_walls += wall_heat[i];
        }
      last_wall_heat_rate = to_walls;
    }



    template <int dim>
    void
    ThermalSolver<dim>::integrate(Particles<dim> &particles, const double dt)
    {
      const std::size_t n = particles.n_particles();
      if (roles.size() != n)
        throw std::logic_error(
          "ThermalSolver::integrate: call compute_rates() on the same "
          "particles first");
      const bool       sol   = particles.solidification_enabled;
      const bool       track = heat_settings.solidification.enabled;
      const double     t     = current_time;
      constexpr double nan   = std::numeric_limits<double>::quiet_NaN();

      const int team = team_size(n);
#pragma omp parallel for num_threads(team) if (team > 1) schedule(static)
      for (std::size_t i = 0; i < n; ++i)
        {
          if (roles[i] != ThermalRole::active)
            continue;
          const EnthalpyModel &m = model(particles, i);
          // After solve_implicit() the arrays hold the step's solution; the
          // outputs need the state the step started from.
          const double T_old =
            implicit_pending ? start_temperature[i] : particles.temperature[i];
          const double f_old = !sol             ? 0. :
                               implicit_pending ? start_solid_fraction[i] :
                                                  particles.solid_fraction[i];
          particles.enthalpy[i] += dt * particles.enthalpy_rate[i];
          const ThermalState s     = m.state(particles.enthalpy[i]);
          particles.temperature[i] = s.temperature;
          if (sol)
            particles.solid_fraction[i] = s.solid_fraction;
          if (track && m.solidifies())
            outputs.update(particles.id[i],
                           t,
                           dt,
                           T_old,
                           s.temperature,
                           f_old,
                           s.solid_fraction,
                           want_gradient[i] ? norm(gradient[i]) : nan);
        }

      double to_walls = 0.;
      for (std::size_t i = 0; i < n; ++i)
        to_walls += wall_heat[i];
      energy.heat_to_walls += dt * to_walls;

      if (track)
        {
          const CoherencyChange change =
            update_coherency(particles, heat_settings.solidification);
          energy.kinetic_energy_removed_at_freezing +=
            change.kinetic_energy_removed;
          frozen_count += change.n_frozen;
        }

      energy.content = content(particles);
      current_time += dt;
      record_step_error(particles, dt);
      if (track)
        outputs.record_solid_fraction(current_time,
                                      mean_solid_fraction(particles));
    }



    template <int dim>
    void
    ThermalSolver<dim>::advance(Particles<dim>      &particles,
                                const CellList<dim> &cells,
                                const double         dt)
    {
      compute_rates(particles, cells);
      integrate(particles, dt);
    }



    template <int dim>
    double
    ThermalSolver<dim>::time_step_limit(const Particles<dim> &particles) const
    {
      double               alpha_max = 0.;
      const std::ptrdiff_t n         = particles.n_particles();
      const int            team      = team_size(n);
      // Every explicit step asks for it: in parallel (a maximum does not
      // depend on the order).
#pragma omp parallel for num_threads(team) if (team > 1) schedule(static) \
  reduction(max                                                           \
            : alpha_max)
      for (std::ptrdiff_t i = 0; i < n; ++i)
        {
          if (role(particles, i) != ThermalRole::active)
            continue;
          const EnthalpyModel &m = model(particles, i);
          const double         T = particles.temperature[i];
          const double         f_s =
            particles.solidification_enabled ? particles.solid_fraction[i] : 0.;
          const double alpha = m.conductivity({T, f_s}) /
                               (particles.density[i] * m.specific_heat(T));
          alpha_max = std::max(alpha_max, alpha);
        }
      if (!(alpha_max > 0.))
        return std::numeric_limits<double>::infinity();
      const double h = conduction.smoothing_length();
      return heat_settings.time_step_factor * h * h / alpha_max;
    }



    template <int dim>
    double
    ThermalSolver<dim>::viscosity(const Particles<dim> &particles,
                                  const std::size_t     i) const
    {
      const EnthalpyModel &m  = model(particles, i);
      const double         mu = m.liquid_viscosity(particles.temperature[i]);
      if (!m.solidifies() || !particles.solidification_enabled)
        return mu;
      return mushy_viscosity(heat_settings.solidification,
                             mu,
                             particles.solid_fraction[i]);
    }



    template <int dim>
    double
    ThermalSolver<dim>::mean_solid_fraction(
      const Particles<dim> &particles) const
    {
      if (!particles.solidification_enabled)
        return 0.;
      double mass = 0., solid = 0.;
      for (std::size_t i = 0; i < particles.n_particles(); ++i)
        // Melt still in an inlet buffer has not entered the casting.
        if ((particles.kind[i] == ParticleKind::fluid ||
             particles.kind[i] == ParticleKind::frozen) &&
            model(particles, i).solidifies())
          {
            mass += particles.mass[i];
            solid += particles.mass[i] * particles.solid_fraction[i];
          }
      return mass > 0. ? solid / mass : 0.;
    }



    template <int dim>
    void
    ThermalSolver<dim>::save_state(StateArchive      &archive,
                                   const std::string &prefix) const
    {
      archive.put_reals(prefix + "ledger",
                        {energy.initial_content,
                         energy.content,
                         energy.heat_to_walls,
                         energy.net_inflow,
                         energy.kinetic_energy_removed_at_freezing});
      archive.put_reals(prefix + "clock", {current_time, last_wall_heat_rate});
      archive.put_integer(prefix + "frozen_count",
                          static_cast<std::int64_t>(frozen_count));
      outputs.save_state(archive, prefix + "casting_outputs/");
      step_control.save_state(archive, prefix + "implicit_step_control/");
      archive.put_reals(prefix + "previous_rate", previous_rate);
      // What integrate() takes from the last compute_rates(): a run that
      // holds its rates over flow steps (HeatPhysicsModule) continues from
      // a checkpoint with them, wherever the checkpoint falls.
      std::vector<std::int64_t> held_roles, held_want;
      for (const ThermalRole r : roles)
        held_roles.push_back(static_cast<std::int64_t>(r));
      for (const std::uint8_t g : want_gradient)
        held_want.push_back(g);
      archive.put_integers(prefix + "held/roles", held_roles);
      archive.put_integers(prefix + "held/want_gradient", held_want);
      archive.put_reals(prefix + "held/wall_heat", wall_heat);
      state_io::put_vecs<dim>(archive, prefix + "held/gradient", gradient);
    }



    template <int dim>
    void
    ThermalSolver<dim>::load_state(const StateArchive &archive,
                                   const std::string  &prefix)
    {
      const std::vector<double> &l = archive.reals(prefix + "ledger");
      const std::vector<double> &c = archive.reals(prefix + "clock");
      if (l.size() != 5 || c.size() != 2)
        throw std::runtime_error("the saved thermal state is damaged");
      energy.initial_content                    = l[0];
      energy.content                            = l[1];
      energy.heat_to_walls                      = l[2];
      energy.net_inflow                         = l[3];
      energy.kinetic_energy_removed_at_freezing = l[4];
      current_time                              = c[0];
      last_wall_heat_rate                       = c[1];
      frozen_count =
        static_cast<std::size_t>(archive.integer(prefix + "frozen_count"));
      outputs.load_state(archive, prefix + "casting_outputs/");
      step_control.load_state(archive, prefix + "implicit_step_control/");
      previous_rate.clear();
      if (archive.contains(prefix + "previous_rate"))
        previous_rate = archive.reals(prefix + "previous_rate");
      implicit_pending = false;
      roles.clear();
      want_gradient.clear();
      wall_heat.clear();
      gradient.clear();
      if (archive.contains(prefix + "held/roles"))
        {
          for (const std::int64_t r : archive.integers(prefix + "held/roles"))
            roles.push_back(static_cast<ThermalRole>(r));
          for (const std::int64_t g :
               archive.integers(prefix + "held/want_gradient"))
            want_gradient.push_back(static_cast<std::uint8_t>(g));
          wall_heat = archive.reals(prefix + "held/wall_heat");
          gradient = state_io::get_vecs<dim>(archive, prefix + "held/gradient");
        }
    }



    template class ThermalSolver<2>;
    template class ThermalSolver<3>;
  } // namespace sph
} // namespace sphcast
