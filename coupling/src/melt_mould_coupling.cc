#include <algorithm>
#include <cmath>
#include <limits>
#include <sphcast/common/section_timer.h>
#include <sphcast/coupling/melt_mould_coupling.h>
#include <stdexcept>

namespace sphcast
{
  namespace coupling
  {
    template <int dim>
    MeltMouldCoupling<dim>::MeltMouldCoupling(
      sph::Simulation<dim>                        &simulation,
      std::shared_ptr<sph::HeatPhysicsModule<dim>> heat_module,
      fem::MouldSolver<dim>                       &mould_solver,
      const CouplingSettings                      &coupling_settings,
      const fem::MouldSettings                    *mould_settings)
      : sim(simulation)
      , thermal(std::move(heat_module))
      , mould(mould_solver)
      , settings(coupling_settings)
    {
      if (!(settings.interface_tolerance > 0.))
        throw std::invalid_argument("MeltMouldCoupling: the interface "
                                    "tolerance must be > 0");
      if (settings.other_wall_material == settings.mould_material)
        throw std::invalid_argument("MeltMouldCoupling: the material of "
                                    "other walls must differ from the "
                                    "mould's");
      // Chosen by stiffness, the scheme goes implicit only where the mould
      // mesh is fixed (the implicit iterations roll the mould back).
      if (settings.scheme == CouplingScheme::automatic &&
          mould_settings != nullptr && mould_settings->adaptive_refinement)
        settings.scheme = CouplingScheme::explicit_staggered;
      const bool implicit =
        settings.scheme != CouplingScheme::explicit_staggered;
      if (implicit)
        {
          if (mould_settings != nullptr && mould_settings->adaptive_refinement)
            throw std::invalid_argument(
              "MeltMouldCoupling: the implicit scheme needs a fixed mould "
              "mesh (its iterations go back to a snapshot of the mould's "
              "temperatures, which holds no mesh)");
          if (!(settings.relaxation > 0. && settings.relaxation <= 1.) ||
              settings.max_iterations == 0 || !(settings.tolerance > 0.))
            throw std::invalid_argument(
              "MeltMouldCoupling: relaxation in (0, 1], at least one "
              "iteration and a positive tolerance");
        }

      sph::Particles<dim> &p = sim.particles();
      // The coupling is the only path between melt and mould: the
      // conduction sum takes no heat across the mould walls and hands the
      // pairs it meets to the exchange module.
      thermal->solver().set_wall_type(settings.mould_material,
                                      sph::ThermalWallType::coupled,
                                      0.);

      const auto &points  = mould.interface_points();
      const auto &normals = mould.interface_normals();
      if (points.empty())
        throw std::logic_error("MeltMouldCoupling: the mould has no "
                               "interface points");
      auto nearest_point = [&](const sph::Vec<dim> &x, double &d2_best) {
        d2_best           = std::numeric_limits<double>::infinity();
        unsigned int best = 0;
        for (unsigned int q = 0; q < points.size(); ++q)
          {
            double d2 = 0.;
            for (int d = 0; d < dim; ++d)
              d2 += (points[q][d] - x[d]) * (points[q][d] - x[d]);
            if (d2 < d2_best)
              {
                d2_best = d2;
                best    = q;
              }
          }
        return best;
      };

      // Which walls are the mould. A wall particle behind the surface at
      // its nearest interface point and within reach of it lies in the
      // mould (or a fraction of a spacing outside its mesh, at a corner).
      // The reach allows for the lateral offset to the nearest face
      // quadrature point, at most the face size, which the point's weight
      // bounds (its share of the face: length in 2D, area in 3D); O(n),
      // where the nearest-neighbour gaps between points would cost O(n^2).
      const double dp       = sim.particle_spacing();
      const auto  &weights  = mould.interface_weights();
      double       face_max = 0.;
      for (const double w : weights)
        face_max = std::max(face_max, dim == 2 ? w : std::sqrt(w));
      const double reach = 2. * sim.smoothing_length() + dp + face_max;

      std::vector<std::array<double, dim>> samples;
      std::uint64_t                        max_id = 0;
      for (std::size_t i = 0; i < p.n_particles(); ++i)
        if (p.kind[i] == sph::ParticleKind::wall &&
            p.material[i] == settings.mould_material)
          {
            double             d2       = 0.;
            const unsigned int q        = nearest_point(p.position[i], d2);
            double             in_front = 0.;
            for (int d = 0; d < dim; ++d)
              in_front += (p.position[i][d] - points[q][d]) * normals[q][d];
            if (in_front < 0.5 * dp && std::sqrt(d2) <= reach)
              {
                wall_ids.push_back(p.id[i]);
                max_id = std::max(max_id, p.id[i]);
                std::array<double, dim> x;
                for (int d = 0; d < dim; ++d)
                  x[d] = p.position[i][d];
                samples.push_back(x);
                interface_point_of_sample.push_back(q);
                sph::Vec<dim> n;
                for (int d = 0; d < dim; ++d)
                  n[d] = normals[q][d];
                normal_of_sample.push_back(n);
              }
            else
              {
                p.material[i] = settings.other_wall_material;
                ++n_other_walls;
              }
          }
      if (wall_ids.empty())
        throw std::logic_error("MeltMouldCoupling: the scene has no mould "
                               "wall particles");
      sample_of_id.assign(max_id + 1, -1);
      for (std::size_t s = 0; s < wall_ids.size(); ++s)
        sample_of_id[wall_ids[s]] = static_cast<long>(s);
      {
        std::vector<sph::Vec<dim>> x(samples.size());
        for (std::size_t s = 0; s < samples.size(); ++s)
          for (int d = 0; d < dim; ++d)
            x[s][d] = samples[s][d];
        std::array<bool, dim> periodic;
        for (int d = 0; d < dim; ++d)
          periodic[d] = sim.cell_list().is_periodic(d);
        footprints =
          std::make_unique<InterfaceFootprints<dim>>(x,
                                                     interface_point_of_sample,
                                                     points,
                                                     weights,
                                                     dp,
                                                     periodic,
                                                     sim.domain());
      }

      if (n_other_walls > 0)
        {
          // The walls outside the mould do what the heat settings say
          // (their temperature was set when the thermal solver started).
          const sph::ThermalWallSettings &w = thermal->solver().settings().wall;
          thermal->solver().set_wall_type(settings.other_wall_material,
                                          w.type,
                                          w.heat_transfer_coefficient);
          // Conducting walls now carry enthalpy that the ledger must count.
          thermal->solver().restart_ledger(p);
        }

      // A wall particle outside the mould's mesh (beside a corner where
      // the cavity meets the mould's outer face, e.g. under a pouring
      // basin) reads the mould at the interface point that takes its heat:
      // read at the nearest point of the mesh instead, it saw a cooler
      // spot than the corner node its heat piled onto, which rose above
      // the melt's temperature (877 C under 700 C melt, gravity_plate_2d).
      const std::vector<unsigned int> outside =
        mould.set_sample_points(samples);
      if (!outside.empty())
        {
          for (const unsigned int s : outside)
            for (int d = 0; d < dim; ++d)
              samples[s][d] = points[interface_point_of_sample[s]][d];
          mould.set_sample_points(samples);
        }
      n_samples_outside_mesh = outside.size();

      exchange_module =
        std::make_shared<MouldWallExchange<dim>>(thermal,
                                                 settings.mould_material,
                                                 sim.settings().kernel,
                                                 sim.particle_spacing());
      exchange_module->set_heat_transfer_coefficient(
        settings.heat_transfer_coefficient);
      sim.add_module(exchange_module);
      // The implicit heat step at rest sees the exchange at every Newton
      // iterate.
      thermal->add_implicit_term(exchange_module.get());

      heat_by_point.assign(points.size(), 0.);
      const std::vector<double> T_samples = mould.sample_temperatures();
      send_mould_state(p, T_samples, mould.sample_conductivities());
      energy.start(melt_energy(), mould.stored_energy());

      // The error control's scale: the melt's hottest (the poured melt's
      // temperature, or the hottest particle already there) against the
      // coldest cavity wall.
      double T_hot = thermal->solver().settings().initial_temperature;
      for (std::size_t i = 0; i < p.n_particles(); ++i)
        if (p.kind[i] != sph::ParticleKind::wall)
          T_hot = std::max(T_hot, p.temperature[i]);
      const double T_cold =
        *std::min_element(T_samples.begin(), T_samples.end());
      delta_T_ref       = std::max(1., std::abs(T_hot - T_cold));
      current_sub_steps = settings.sph_steps_per_coupling_step > 0 ?
                            settings.sph_steps_per_coupling_step :
                            1;
      current_implicit =
        settings.scheme == CouplingScheme::implicit_fixed_point;
    }

    template <int dim>
    MeltMouldCoupling<dim>::~MeltMouldCoupling() = default;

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
    MeltMouldCoupling<dim>::send_mould_state(sph::Particles<dim>       &p,
                                             const std::vector<double> &T,
                                             const std::vector<double> &k)
    {
      std::vector<double>        k_of_particle(p.n_particles(), 0.);
      std::vector<sph::Vec<dim>> n_of_particle(p.n_particles());
      for (std::size_t i = 0; i < p.n_particles(); ++i)
        {
          const long s = sample_of(p, i);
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
    MeltMouldCoupling<dim>::collect_interface_heat(
      const sph::Particles<dim> &p,
      const std::vector<double> &per_particle) const
    {
      std::vector<double> q(mould.interface_points().size(), 0.);
      for (std::size_t i = 0; i < p.n_particles(); ++i)
        {
          const long s = sample_of(p, i);
          if (s >= 0)
            footprints->spread(s, per_particle[i], q);
        }
      return q;
    }

    template <int dim>
    bool
    MeltMouldCoupling<dim>::melt_flows() const
    {
      return sim.settings().flow_active_at(sim.time());
    }

    template <int dim>
    bool
    MeltMouldCoupling<dim>::chooses_length() const
    {
      return settings.sph_steps_per_coupling_step == 0 &&
             thermal->implicit_at_rest() && !melt_flows();
    }

    template <int dim>
    double
    MeltMouldCoupling<dim>::step(const double until)
    {
      step_until = until;
      // Profile: what the SPH steps and the FEM solve inside do not take
      // is the coupling's own cost (sampling, state exchange, ledger,
      // snapshots of the implicit scheme and of the error control).
      SectionTimer::Scope       timer("coupling_exchange");
      const std::vector<double> T      = mould.sample_temperatures();
      const std::vector<double> k      = mould.sample_conductivities();
      const std::vector<double> T_wall = mould.interface_temperatures();
      const bool adaptive = settings.sph_steps_per_coupling_step == 0;

      // A step may bring what the K chosen before it could not foresee:
      // while the melt flows, the first contact of a cavity wall (a K grown
      // while no melt touched the mould, or against walls already warm);
      // at rest with the explicit heat step, the melt beginning to freeze
      // at the wall, whose latent heat then flows for the whole step at
      // the temperature the melt saw at its start (without a bound on K,
      // 1 482 SPH steps of 9 ms in the main case: a mould corner went to
      // 825 degC under a 700 degC melt). Such a step, with an error far
      // above the tolerance, is redone from a snapshot with the K its own
      // estimate asks for. With the implicit heat step at rest a coupling
      // step is one heat step whose length the estimate holds, and no step
      // is redone.
      //
      // With the scheme chosen by stiffness, a staggered step that turns
      // out stiff (sigma > 1: the first step, or one longer than the last
      // measured stiffness allowed for) is redone, implicitly if even one
      // SPH step is stiff; the snapshot is taken where that can happen.
      //
      // At rest with the implicit heat step a coupling step is one SPH
      // step whose length the control chooses (step_length_limit), K = 1.
      const bool by_length = chooses_length();
      if (by_length)
        {
          current_sub_steps = 1;
          // Not shortened to end at the run's end time: a restart from the
          // final checkpoint of a shorter run then continues as the longer
          // run would have (as K sub-steps do, the last step ending past
          // the end time).
          thermal->set_step_limit(step_length_limit);
        }
      else
        thermal->set_step_limit(std::numeric_limits<double>::infinity());
      // The coming step's length over the last one's, for the predictor
      // and the stiffness projected to it; a redone step is shorter, so
      // its midpoint lies nearer the start.
      auto planned_ratio = [&] {
        return by_length && last_step_length > 0. ?
                 std::min(step_length_limit,
                          thermal->planned_implicit_step(sim.particles())) /
                   last_step_length :
                 double(current_sub_steps) /
                   double(std::max(1u, last_steps_taken));
      };
      const bool automatic = settings.scheme == CouplingScheme::automatic;
      const bool may_redo  = adaptive && !by_length;
      const bool may_turn_stiff =
        automatic && adaptive && !current_implicit &&
        (last_change.empty() || last_sigma * planned_ratio() >= 0.5);
      StateArchive start;
      if (current_implicit || may_redo || may_turn_stiff)
        save_snapshot(start);
      double dt = 0.;
      for (unsigned int attempt = 0;; ++attempt)
        {
          const bool implicit         = current_implicit;
          dt                          = advance_scheme(implicit,
                              current_sub_steps,
                              adaptive && !implicit ?
                                                         predicted_midpoint(T, planned_ratio()) :
                                                         T,
                              k,
                              start);
          const unsigned int  n_taken = last_pass_steps;
          std::vector<double> wall_change;
          std::vector<double> change =
            assess_step(T, T_wall, dt, implicit, n_taken, wall_change);
          choose_next_step(n_taken, implicit, dt);
          const bool too_inaccurate =
            may_redo && last_error > 4. * settings.interface_tolerance &&
            n_taken > 1;
          const bool turned_stiff =
            (may_turn_stiff || may_redo) && automatic && !implicit &&
            last_sigma > 1. && (n_taken > 1 || current_implicit || by_length);
          if (!((too_inaccurate || turned_stiff) && attempt < 8))
            {
              last_change      = std::move(change);
              last_wall_change = std::move(wall_change);
              last_step_length = dt;
              last_steps_taken = n_taken;
              max_steps_taken  = std::max(max_steps_taken, n_taken);
              if (implicit)
                ++implicit_steps;
              break;
            }
          // Back to t^n with the shorter step (the snapshot holds the
          // coupling's own state, the step control's included).
          const unsigned int K_redo        = current_sub_steps;
          const bool         implicit_redo = current_implicit;
          const double       length_redo   = step_length_limit;
          load_snapshot(start);
          current_sub_steps = K_redo;
          current_implicit  = implicit_redo;
          step_length_limit = length_redo;
          if (by_length)
            thermal->set_step_limit(step_length_limit);
          ++rejected_steps;
        }
      return dt;
    }

    template <int dim>
    std::vector<double>
    MeltMouldCoupling<dim>::predicted_midpoint(const std::vector<double> &T,
                                               const double planned_ratio) const
    {
      // The staggered scheme's melt sees one temperature for the whole
      // step; the start's lags the mould by half the step's change, and
      // step after step the lag moves the same sign of heat: a first-order
      // bias that adds up over the run (the sand half-space ran 2 % of
      // Delta T hot after 1 s at a local error of 0.3 %). The midpoint,
      // extrapolated from the last step's change at the planned length,
      // removes it to second order. The heat is still the heat exchanged
      // with what the melt saw, so the ledger is exact as before.
      if (last_change.size() != T.size() || last_steps_taken == 0)
        return T;
      const double        ratio = 0.5 * planned_ratio;
      std::vector<double> T_mid(T);
      for (std::size_t s = 0; s < T.size(); ++s)
        T_mid[s] += ratio * last_change[s];
      return T_mid;
    }

    template <int dim>
    double
    MeltMouldCoupling<dim>::advance_scheme(const bool                 implicit,
                                           const unsigned int         sub_steps,
                                           const std::vector<double> &T,
                                           const std::vector<double> &k,
                                           const StateArchive        &start)
    {
      if (!implicit)
        return advance_with(T, k, sub_steps);
      return advance_implicit(sub_steps, T, k, start);
    }

    template <int dim>
    double
    MeltMouldCoupling<dim>::advance_implicit(const unsigned int sub_steps,
                                             const std::vector<double> &T,
                                             const std::vector<double> &k,
                                             const StateArchive        &start)
    {
      // Fixed point T_seen = T_mould^{n+1}(Q(T_seen)) with Aitken's
      // dynamic relaxation (Irons & Tuck 1969; Kuettler & Wall 2008): the
      // map's slope is about -G Dt / C (interface conductance over the heat
      // capacity of the mould layer the wall particles sample), below -1
      // exactly where the explicit scheme oscillates, so plain iteration
      // would diverge there; Aitken estimates the slope from two residuals.
      // The conductivities stay those of t^n (the lag is harmless: k(T)
      // varies slowly against the interface temperature's swing).
      //
      // Every iteration is the real coupling step from the snapshot of t^n:
      // the melt may flow, be poured, leave through an outlet or freeze in
      // it, and the mould's clock (time-dependent boundaries, die cycles)
      // is the real one. The pass that meets the tolerance is kept as it
      // is, so the step costs exactly its iterations.
      std::vector<double> T_seen    = T, r_old, r(T.size());
      double              omega     = settings.relaxation;
      unsigned int        passes    = 0;
      double              r_max     = 0.;
      bool                converged = false;
      double              dt        = 0.;
      for (unsigned int it = 0; it < settings.max_iterations; ++it)
        {
          if (it > 0)
            load_snapshot(start);
          dt = advance_with(T_seen, k, sub_steps);
          ++passes;
          const std::vector<double> T_new = mould.sample_temperatures();
          r_max                           = 0.;
          for (std::size_t s = 0; s < r.size(); ++s)
            {
              r[s]  = T_new[s] - T_seen[s];
              r_max = std::max(r_max, std::abs(r[s]));
            }
          if (!std::isfinite(r_max))
            throw std::runtime_error("MeltMouldCoupling: implicit "
                                     "iterations diverged");
          if (r_max <= settings.tolerance)
            {
              converged = true;
              break;
            }
          if (!r_old.empty())
            {
              double num = 0., den = 0.;
              for (std::size_t s = 0; s < r.size(); ++s)
                {
                  const double dr = r[s] - r_old[s];
                  num += r_old[s] * dr;
                  den += dr * dr;
                }
              if (den > 0.)
                omega = -omega * num / den;
              // Keep it an under-relaxation: the slope is negative, so the
              // optimal factor 1/(1 - slope) lies in (0, 1].
              omega = std::min(1., std::max(1e-4, omega));
            }
          for (std::size_t s = 0; s < r.size(); ++s)
            T_seen[s] += omega * r[s];
          r_old = r;
        }
      // The statistics after the last roll-back (which restores them).
      if (!converged)
        {
          // The last relaxed iterate, as the best estimate there is.
          load_snapshot(start);
          dt = advance_with(T_seen, k, sub_steps);
          ++unconverged_steps;
        }
      last_iteration_count      = passes;
      last_fixed_point_residual = r_max;
      total_iteration_count += passes;
      max_iteration_count = std::max(max_iteration_count, passes);
      return dt;
    }

    template <int dim>
    void
    MeltMouldCoupling<dim>::save_snapshot(StateArchive &snapshot) const
    {
      sim.save_state(snapshot);
      mould.save_state(snapshot);
      save_state(snapshot);
    }

    template <int dim>
    void
    MeltMouldCoupling<dim>::load_snapshot(const StateArchive &snapshot)
    {
      sim.load_state(snapshot);
      mould.load_state(snapshot);
      load_state(snapshot);
    }

    template <int dim>
    void
    MeltMouldCoupling<dim>::save_state(StateArchive &a) const
    {
      energy.save_state(a, "coupling/energy_ledger/");
      a.put_reals("coupling/interface_heat_by_point", heat_by_point);
      a.put_reals("coupling/totals",
                  {total_interface_heat, last_rate, last_fixed_point_residual});
      a.put_integers("coupling/implicit_counters",
                     {last_iteration_count,
                      unconverged_steps,
                      static_cast<std::int64_t>(total_iteration_count),
                      max_iteration_count});
      a.put_integer("coupling/n_mould_wall_particles",
                    static_cast<std::int64_t>(wall_ids.size()));
      a.put_integers("coupling/step_control",
                     {current_sub_steps,
                      last_steps_taken,
                      current_implicit ? 1 : 0,
                      static_cast<std::int64_t>(implicit_steps),
                      static_cast<std::int64_t>(rejected_steps),
                      max_steps_taken,
                      last_step_exchanged ? 1 : 0});
      a.put_reals("coupling/step_control_reals",
                  {delta_T_ref, last_step_length, last_error, last_sigma});
      a.put_reals("coupling/last_change", last_change);
      a.put_reals("coupling/last_wall_change", last_wall_change);
      a.put_real("coupling/step_length_limit", step_length_limit);
    }

    template <int dim>
    void
    MeltMouldCoupling<dim>::load_state(const StateArchive &a)
    {
      if (a.integer("coupling/n_mould_wall_particles") !=
            static_cast<std::int64_t>(wall_ids.size()) ||
          a.reals("coupling/interface_heat_by_point").size() !=
            heat_by_point.size())
        throw std::runtime_error("the saved coupling state is of another "
                                 "mould or scene");
      energy.load_state(a, "coupling/energy_ledger/");
      heat_by_point             = a.reals("coupling/interface_heat_by_point");
      const auto &totals        = a.reals("coupling/totals");
      total_interface_heat      = totals.at(0);
      last_rate                 = totals.at(1);
      last_fixed_point_residual = totals.at(2);
      const auto &counters      = a.integers("coupling/implicit_counters");
      last_iteration_count      = static_cast<unsigned int>(counters.at(0));
      unconverged_steps         = static_cast<unsigned int>(counters.at(1));
      total_iteration_count     = static_cast<unsigned long>(counters.at(2));
      max_iteration_count       = static_cast<unsigned int>(counters.at(3));
      const auto &control       = a.integers("coupling/step_control");
      current_sub_steps         = static_cast<unsigned int>(control.at(0));
      last_steps_taken          = static_cast<unsigned int>(control.at(1));
      current_implicit          = control.at(2) != 0;
      implicit_steps            = static_cast<unsigned long>(control.at(3));
      rejected_steps            = static_cast<unsigned long>(control.at(4));
      max_steps_taken           = static_cast<unsigned int>(control.at(5));
      last_step_exchanged       = control.at(6) != 0;
      const auto &control_reals = a.reals("coupling/step_control_reals");
      delta_T_ref               = control_reals.at(0);
      last_step_length          = control_reals.at(1);
      last_error                = control_reals.at(2);
      last_sigma                = control_reals.at(3);
      last_change               = a.reals("coupling/last_change");
      last_wall_change          = a.reals("coupling/last_wall_change");
      step_length_limit         = a.contains("coupling/step_length_limit") ?
                                    a.real("coupling/step_length_limit") :
                                    std::numeric_limits<double>::infinity();
    }

    template <int dim>
    double
    MeltMouldCoupling<dim>::advance_with(const std::vector<double> &T_seen,
                                         const std::vector<double> &k_seen,
                                         const unsigned int         sub_steps)
    {
      const double t0                   = sim.time();
      const double mould_inflow_0       = mould.boundary_heat_inflow();
      const sph::ThermalEnergyLedger l0 = thermal->solver().ledger();
      send_mould_state(sim.particles(), T_seen, k_seen);
      exchange_module->reset_accumulated_heat();

      // The melt's energy change is summed particle by particle as
      // m (H_after - H_before): the difference of the two totals would lose
      // the digits the ledger checks, and so would m H_after - m H_before
      // (each product is rounded at the size of the whole enthalpy, 1e-13
      // of a particle's 2.6 kJ/m, against 4 mJ/m on the first contact).
      const sph::Particles<dim> &p       = sim.particles();
      auto                       evolves = [&](const std::size_t i) {
        return thermal->solver().role(p, i) == sph::ThermalRole::active;
      };
      energy_before.assign(p.next_id, 0.);
      mass_before.assign(p.next_id, 0.);
      present_before.assign(p.next_id, 0);
      for (std::size_t i = 0; i < p.n_particles(); ++i)
        if (evolves(i))
          {
            energy_before[p.id[i]]  = p.enthalpy[i];
            mass_before[p.id[i]]    = p.mass[i];
            present_before[p.id[i]] = 1;
          }

      // A step chosen here that starts with no melt on the mould ends at
      // the first contact: the mould has had nothing to answer, and the
      // contact's onset is resolved from its first SPH step on.
      const bool ends_at_contact =
        settings.sph_steps_per_coupling_step == 0 && !last_step_exchanged;
      // While the melt flows a step chosen here also ends once the melt may
      // have moved a kernel support 2h: no wall is wetted and left again
      // within one step unseen by the mould, and new contacts are few
      // enough for the error estimate to judge.
      const bool bounded_by_motion = settings.sph_steps_per_coupling_step == 0;
      const double support         = 2. * sim.smoothing_length();
      double       moved           = 0.;
      last_pass_steps              = 0;
      for (unsigned int k = 0; k < sub_steps; ++k)
        {
          const double t_before = sim.time();
          sim.step();
          ++last_pass_steps;
          if (bounded_by_motion && melt_flows())
            {
              double v2 = 0.;
              for (std::size_t i = 0; i < p.n_particles(); ++i)
                if (p.kind[i] == sph::ParticleKind::fluid)
                  v2 = std::max(v2, sph::norm_square(p.velocity[i]));
              moved += std::sqrt(v2) * (sim.time() - t_before);
            }
          if ((ends_at_contact &&
               exchange_module->heat_rate_into_mould() != 0.) ||
              moved >= support ||
              (settings.max_coupling_step > 0. &&
               sim.time() - t0 >= settings.max_coupling_step) ||
              sim.time() >= step_until)
            break;
        }
      const double dt = sim.time() - t0;

      double melt_change = 0.;
      for (std::size_t i = 0; i < p.n_particles(); ++i)
        if (evolves(i))
          {
            const std::uint64_t id = p.id[i];
            if (id < present_before.size() && present_before[id] == 1)
              {
                melt_change += p.mass[i] * (p.enthalpy[i] - energy_before[id]);
                present_before[id] = 2;
              }
            else
              melt_change += p.mass[i] * p.enthalpy[i];
          }
      // Particles gone since (outflow) take their whole enthalpy along;
      // their mass is the same as before (it never changes).
      for (std::size_t id = 0; id < present_before.size(); ++id)
        if (present_before[id] == 1)
          melt_change -= mass_before[id] * energy_before[id];
      const sph::ThermalEnergyLedger &l1 = thermal->solver().ledger();
      // Poured-in enthalpy is not heat from the mould; heat to thermal walls
      // that are not the mould left the system.
      melt_change -= l1.net_inflow - l0.net_inflow;
      const double to_other_walls = l1.heat_to_walls - l0.heat_to_walls;

      const std::vector<double> q =
        collect_interface_heat(p, exchange_module->accumulated_heat());
      last_point_heat = q;
      double Q        = 0.;
      for (std::size_t i = 0; i < q.size(); ++i)
        {
          Q += q[i];
          heat_by_point[i] += q[i];
        }
      mould.set_interface_heat(q);
      {
        SectionTimer::Scope fem_timer("fem_solve");
        mould.advance(dt);
      }

      total_interface_heat += Q;
      last_rate = dt > 0 ? Q / dt : 0.;
      // Heat that left the mould through its other boundaries (outer
      // surface, cooling channels) this step.
      const double outer_loss =
        -((mould.boundary_heat_inflow() - mould_inflow_0) - Q);
      // The mould's change summed point by point over the step, for the
      // same reason as the melt's: stored_energy() - E_before would round
      // at the size of the whole content (~1e-16 of 6.5e5 J/m) against a
      // first contact of a few mJ/m.
      energy.record(melt_change,
                    mould.last_stored_energy_change(),
                    outer_loss + to_other_walls,
                    std::max({std::abs(Q),
                              std::abs(outer_loss),
                              std::abs(to_other_walls),
                              std::abs(l1.net_inflow - l0.net_inflow)}));
      // melt_change is net of inflow already; what the other walls took is
      // not the mould's.
      energy.record_interface(-(melt_change + to_other_walls),
                              Q,
                              std::abs(l1.net_inflow - l0.net_inflow) +
                                std::abs(to_other_walls));
      return dt;
    }

    template class MeltMouldCoupling<2>;
    template class MeltMouldCoupling<3>;
  } // namespace coupling
} // namespace sphcast
