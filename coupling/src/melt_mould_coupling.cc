#include <sphcast/coupling/melt_mould_coupling.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace sphcast
{
  namespace coupling
  {
    template <int dim>
    MeltMouldCoupling<dim>::MeltMouldCoupling(
      sph::Simulation<dim>                    &simulation,
      std::shared_ptr<const sph::HeatPhysicsModule<dim>> heat_module,
      fem::MouldSolver<dim>                   &mould_solver,
      const CouplingSettings                  &coupling_settings)
      : sim(simulation)
      , thermal(std::move(heat_module))
      , mould(mould_solver)
      , settings(coupling_settings)
    {
      if (settings.sph_steps_per_coupling_step == 0)
        throw std::invalid_argument("MeltMouldCoupling: K must be >= 1");
      const sph::Particles<dim> &p = sim.particles();
      for (std::size_t i = 0; i < p.n_particles(); ++i)
        if (p.kind[i] == sph::ParticleKind::wall &&
            p.material[i] == settings.mould_material)
          {
            if (thermal->solver().role(p, i) != sph::ThermalRole::adiabatic)
              throw std::logic_error(
                "MeltMouldCoupling: the thermal solver must treat the mould "
                "wall material as adiabatic; the coupling is its only path");
            wall_ids.push_back(p.id[i]);
          }
      if (wall_ids.empty())
        throw std::logic_error("MeltMouldCoupling: the scene has no mould "
                               "wall particles");

      // The mould is static: sample points and the interface point each
      // wall particle deposits into are found once.
      std::uint64_t max_id = 0;
      for (const auto id : wall_ids)
        max_id = std::max(max_id, id);
      sample_of_id.assign(max_id + 1, -1);
      std::vector<std::array<double, dim>> samples(wall_ids.size());
      for (std::size_t i = 0, s = 0; i < p.n_particles(); ++i)
        if (p.kind[i] == sph::ParticleKind::wall &&
            p.material[i] == settings.mould_material)
          {
            for (int d = 0; d < dim; ++d)
              samples[s][d] = p.position[i][d];
            sample_of_id[p.id[i]] = static_cast<long>(s);
            ++s;
          }
      mould.set_sample_points(samples);

      const auto &points  = mould.interface_points();
      const auto &normals = mould.interface_normals();
      if (points.empty())
        throw std::logic_error("MeltMouldCoupling: the mould has no "
                               "interface points");
      interface_point_of_sample.resize(samples.size());
      normal_of_sample.resize(samples.size());
      for (std::size_t s = 0; s < samples.size(); ++s)
        {
          double       best = std::numeric_limits<double>::infinity();
          unsigned int arg  = 0;
          for (unsigned int q = 0; q < points.size(); ++q)
            {
              double d2 = 0.;
              for (int d = 0; d < dim; ++d)
                d2 += (points[q][d] - samples[s][d]) *
                      (points[q][d] - samples[s][d]);
              if (d2 < best)
                {
                  best = d2;
                  arg  = q;
                }
            }
          interface_point_of_sample[s] = arg;
          for (int d = 0; d < dim; ++d)
            normal_of_sample[s][d] = normals[arg][d];
        }

      exchange_module = std::make_shared<MouldWallExchange<dim>>(
        thermal,
        settings.mould_material,
        sim.settings().kernel,
        sim.particle_spacing());
      exchange_module->set_heat_transfer_coefficient(
        settings.heat_transfer_coefficient);
      sim.add_module(exchange_module);

      send_mould_state(mould.sample_temperatures(),
                       mould.sample_conductivities());
      energy.start(melt_energy(), mould.stored_energy());
    }

    template <int dim>
    double
    MeltMouldCoupling<dim>::time() const
    {
      return sim.time();
    }

    template <int dim>
    double
    MeltMouldCoupling<dim>::melt_energy() const
    {
      const sph::ThermalEnergyLedger &l = thermal->solver().ledger();
      return l.content - l.net_inflow + l.heat_to_walls;
    }

    template <int dim>
    void
    MeltMouldCoupling<dim>::send_mould_state(const std::vector<double> &T,
                                             const std::vector<double> &k)
    {
      sph::Particles<dim> &p = sim.particles();
      std::vector<double>  k_of_particle(p.n_particles(), 0.);
      std::vector<sph::Vec<dim>> n_of_particle(p.n_particles());
      for (std::size_t i = 0; i < p.n_particles(); ++i)
        {
          if (p.id[i] >= sample_of_id.size())
            continue;
          const long s = sample_of_id[p.id[i]];
          if (s < 0)
            continue;
          p.temperature[i] = T[s];
          k_of_particle[i] = k[s];
          n_of_particle[i] = normal_of_sample[s];
        }
      exchange_module->set_wall_conductivity(std::move(k_of_particle));
      exchange_module->set_surface_normals(std::move(n_of_particle));
    }

    template <int dim>
    std::vector<double>
    MeltMouldCoupling<dim>::collect_interface_heat() const
    {
      const sph::Particles<dim> &p    = sim.particles();
      const auto                &heat = exchange_module->accumulated_heat();
      std::vector<double>        q(mould.interface_points().size(), 0.);
      for (std::size_t i = 0; i < p.n_particles(); ++i)
        {
          if (p.id[i] >= sample_of_id.size())
            continue;
          const long s = sample_of_id[p.id[i]];
          if (s >= 0)
            q[interface_point_of_sample[s]] += heat[i];
        }
      return q;
    }

    template <int dim>
    double
    MeltMouldCoupling<dim>::step()
    {
      const double t0             = sim.time();
      const double mould_inflow_0 = mould.boundary_heat_inflow();
      const double mould_energy_0 = mould.stored_energy();
      const sph::ThermalEnergyLedger l0 = thermal->solver().ledger();
      send_mould_state(mould.sample_temperatures(),
                       mould.sample_conductivities());
      exchange_module->reset_accumulated_heat();

      // The melt's energy change is summed particle by particle
      // (m H_after - m H_before): the difference of the two totals would
      // lose the digits the ledger checks.
      const sph::Particles<dim> &p = sim.particles();
      auto evolves = [&](const std::size_t i) {
        return thermal->solver().role(p, i) == sph::ThermalRole::active;
      };
      energy_before.assign(p.next_id, 0.);
      present_before.assign(p.next_id, 0);
      for (std::size_t i = 0; i < p.n_particles(); ++i)
        if (evolves(i))
          {
            energy_before[p.id[i]]  = p.mass[i] * p.enthalpy[i];
            present_before[p.id[i]] = 1;
          }

      for (unsigned int k = 0; k < settings.sph_steps_per_coupling_step; ++k)
        sim.step();
      const double dt = sim.time() - t0;

      double melt_change = 0.;
      for (std::size_t i = 0; i < p.n_particles(); ++i)
        if (evolves(i))
          {
            const std::uint64_t id = p.id[i];
            const double        e  = p.mass[i] * p.enthalpy[i];
            if (id < present_before.size() && present_before[id] == 1)
              {
                melt_change += e - energy_before[id];
                present_before[id] = 2;
              }
            else
              melt_change += e;
          }
      for (std::size_t id = 0; id < present_before.size(); ++id)
        if (present_before[id] == 1)
          melt_change -= energy_before[id];
      const sph::ThermalEnergyLedger &l1 = thermal->solver().ledger();
      // Poured-in enthalpy is not heat from the mould; heat to thermal walls
      // that are not the mould left the system.
      melt_change -= l1.net_inflow - l0.net_inflow;
      const double to_other_walls = l1.heat_to_walls - l0.heat_to_walls;

      const std::vector<double> q = collect_interface_heat();
      double                    Q = 0.;
      for (const double v : q)
        Q += v;
      mould.set_interface_heat(q);
      mould.advance(dt);

      total_interface_heat += Q;
      last_rate = dt > 0 ? Q / dt : 0.;
      // Heat that left the mould through its other boundaries (outer
      // surface, cooling channels) this step.
      const double outer_loss =
        -((mould.boundary_heat_inflow() - mould_inflow_0) - Q);
      energy.record(melt_change,
                    mould.stored_energy() - mould_energy_0,
                    outer_loss + to_other_walls);
      return dt;
    }

    template class MeltMouldCoupling<2>;
    template class MeltMouldCoupling<3>;
  } // namespace coupling
} // namespace sphcast
