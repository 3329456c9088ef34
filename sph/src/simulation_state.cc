/**
 * @file
 * The state archive of a scene: Simulation::save_state() and
 * load_state(), everything a restart needs to continue bitwise as the
 * saving run would have.
 */
#include "simulation_implementation.h"

#include <sphcast/sph/state_io.h>
#include <stdexcept>

namespace sphcast
{
  namespace sph
  {
    using namespace internal;

    template <int dim>
    void
    Simulation<dim>::save_state(StateArchive &a) const
    {
      using namespace state_io;
      const Implementation &I = *impl;
      const Particles<dim> &p = I.p;
      const std::string     P = "sph/particles/";
      a.put_integer("sph/dimension", dim);
      put_vecs<dim>(a, P + "position", p.position);
      put_vecs<dim>(a, P + "velocity", p.velocity);
      put_vecs<dim>(a, P + "acceleration", p.acceleration);
      a.put_reals(P + "density", p.density);
      a.put_reals(P + "density_rate", p.density_rate);
      a.put_reals(P + "pressure", p.pressure);
      a.put_reals(P + "mass", p.mass);
      put_ints(a, P + "kind", p.kind);
      put_ints(a, P + "material", p.material);
      put_ints(a, P + "id", p.id);
      a.put_reals(P + "enthalpy", p.enthalpy);
      a.put_reals(P + "enthalpy_rate", p.enthalpy_rate);
      a.put_reals(P + "temperature", p.temperature);
      a.put_reals(P + "solid_fraction", p.solid_fraction);
      a.put_reals(P + "viscosity", p.viscosity);
      a.put_integer(P + "next_id", static_cast<std::int64_t>(p.next_id));
      a.put_integers(P + "flags",
                     {p.heat_enabled ? 1 : 0,
                      p.solidification_enabled ? 1 : 0});
      a.put_real(P + "viscosity_of_new_particles",
                 p.viscosity_of_new_particles);

      put_vecs<dim>(a, "sph/wall_viscous_velocity", I.wall_viscous_velocity);
      put_ints(a, "sph/piston_of", I.piston_of);
      put_ints(a, "sph/inlet_of", I.inlet_of);
      std::vector<double> s_last;
      for (const auto &in : I.inlets)
        s_last.push_back(in.s_last);
      a.put_reals("sph/inlets/s_last", std::move(s_last));

      a.put_real("sph/time", I.time);
      a.put_integer("sph/steps", static_cast<std::int64_t>(I.steps));
      a.put_real("sph/last_dt", I.last_dt);
      a.put_reals("sph/mass_ledger", {I.mass_injected, I.mass_removed});
      a.put_integers("sph/counters",
                     {static_cast<std::int64_t>(I.n_leaked),
                      static_cast<std::int64_t>(I.interactions),
                      static_cast<std::int64_t>(I.fill_capacity),
                      I.cells_valid ? 1 : 0});
      a.put_reals("sph/probe_arrival", I.arrival);
      a.put_reals("sph/fill_site_time", I.fill_site_time);
      if (I.surface_history)
        {
          I.surface_history->save_state(a, "sph/free_surface/");
          a.put_real("sph/free_surface/motion", I.motion_since_surface_sample);
        }
      a.put_integer("sph/n_modules",
                    static_cast<std::int64_t>(I.modules.size()));
      for (std::size_t k = 0; k < I.modules.size(); ++k)
        {
          const std::string prefix = "sph/modules/" + std::to_string(k) + "_" +
                                     I.modules[k]->name() + "/";
          a.put_text(prefix + "name", I.modules[k]->name());
          I.modules[k]->save_state(a, prefix);
        }
    }

    template <int dim>
    void
    Simulation<dim>::load_state(const StateArchive &a)
    {
      using namespace state_io;
      Implementation &I = *impl;
      Particles<dim> &p = I.p;
      if (a.integer("sph/dimension") != dim)
        throw std::runtime_error("the saved SPH state is of another "
                                 "dimension");
      if (a.integer("sph/n_modules") != static_cast<long>(I.modules.size()))
        throw std::runtime_error("the saved SPH state has another set of "
                                 "physics modules");
      if (a.integers("sph/counters").size() != 4 ||
          a.integers("sph/counters")[2] !=
            static_cast<std::int64_t>(I.fill_capacity) ||
          a.reals("sph/inlets/s_last").size() != I.inlets.size() ||
          a.reals("sph/probe_arrival").size() != I.arrival.size())
        throw std::runtime_error("the saved SPH state is of another scene");

      const std::string P = "sph/particles/";
      p.position          = get_vecs<dim>(a, P + "position");
      const std::size_t n = p.position.size();
      p.velocity          = get_vecs<dim>(a, P + "velocity");
      p.acceleration      = get_vecs<dim>(a, P + "acceleration");
      p.density           = a.reals(P + "density");
      p.density_rate      = a.reals(P + "density_rate");
      p.pressure          = a.reals(P + "pressure");
      p.mass              = a.reals(P + "mass");
      p.kind              = get_ints<ParticleKind>(a, P + "kind");
      p.material          = get_ints<std::uint8_t>(a, P + "material");
      p.id                = get_ints<std::uint64_t>(a, P + "id");
      p.enthalpy          = a.reals(P + "enthalpy");
      p.enthalpy_rate     = a.reals(P + "enthalpy_rate");
      p.temperature       = a.reals(P + "temperature");
      p.solid_fraction    = a.reals(P + "solid_fraction");
      p.viscosity         = a.reals(P + "viscosity");
      p.next_id         = static_cast<std::uint64_t>(a.integer(P + "next_id"));
      const auto &flags = a.integers(P + "flags");
      p.heat_enabled    = flags.at(0) != 0;
      p.solidification_enabled     = flags.at(1) != 0;
      p.viscosity_of_new_particles = a.real(P + "viscosity_of_new_particles");
      for (const std::size_t m : {p.velocity.size(),
                                  p.acceleration.size(),
                                  p.density.size(),
                                  p.density_rate.size(),
                                  p.pressure.size(),
                                  p.mass.size(),
                                  p.kind.size(),
                                  p.material.size(),
                                  p.id.size()})
        check_size("sph/particles", m, n);
      for (const auto *v : {&p.enthalpy,
                            &p.enthalpy_rate,
                            &p.temperature,
                            &p.solid_fraction,
                            &p.viscosity})
        if (!v->empty())
          check_size("sph/particles", v->size(), n);

      I.wall_viscous_velocity = get_vecs<dim>(a, "sph/wall_viscous_velocity");
      I.piston_of             = get_ints<std::uint8_t>(a, "sph/piston_of");
      I.inlet_of              = get_ints<std::uint8_t>(a, "sph/inlet_of");
      const auto &s_last      = a.reals("sph/inlets/s_last");
      for (std::size_t k = 0; k < I.inlets.size(); ++k)
        I.inlets[k].s_last = s_last[k];

      I.time               = a.real("sph/time");
      I.steps              = static_cast<unsigned long>(a.integer("sph/steps"));
      I.last_dt            = a.real("sph/last_dt");
      const auto &ledger   = a.reals("sph/mass_ledger");
      I.mass_injected      = ledger.at(0);
      I.mass_removed       = ledger.at(1);
      const auto &counters = a.integers("sph/counters");
      I.n_leaked           = static_cast<std::size_t>(counters[0]);
      I.interactions       = static_cast<std::size_t>(counters[1]);
      I.arrival            = a.reals("sph/probe_arrival");
      I.fill_site_time     = a.reals("sph/fill_site_time");
      if (I.surface_history)
        {
          I.surface_history->load_state(a, "sph/free_surface/");
          I.motion_since_surface_sample = a.real("sph/free_surface/motion");
        }

      for (std::size_t k = 0; k < I.modules.size(); ++k)
        {
          const std::string prefix = "sph/modules/" + std::to_string(k) + "_" +
                                     I.modules[k]->name() + "/";
          if (!a.contains(prefix + "name"))
            throw std::runtime_error("the saved SPH state lacks the module " +
                                     I.modules[k]->name());
          I.modules[k]->load_state(a, prefix);
        }
      // The cell list is a function of the positions: rebuilt, it is the
      // one the saving run held. Left invalid where that run's was (then
      // the next step rebuilds it, reordering on its schedule).
      I.cells_valid = false;
      if (counters[3] != 0)
        I.build_cells();
    }

    template void
    Simulation<2>::save_state(StateArchive &) const;
    template void
    Simulation<2>::load_state(const StateArchive &);
    template void
    Simulation<3>::save_state(StateArchive &) const;
    template void
    Simulation<3>::load_state(const StateArchive &);
  } // namespace sph
} // namespace sphcast
