// The SPH heat and solidification scenes of the tests and of `sphcast
// bench`, moved here from tests/sph so that both run one definition.
#include <cmath>
#include <sphcast/common/units.h>
#include <sphcast/verification/heat_reference_scenes.h>
#include <vector>

namespace sphcast
{
  namespace sph
  {
    namespace reference
    {
      MeltProperties
      constant_material(const double rho, const double k, const double c)
      {
        MeltProperties m;
        m.name          = "constant";
        m.density       = rho;
        m.conductivity  = ThermalPropertyTable(k);
        m.specific_heat = ThermalPropertyTable(c);
        return m;
      }

      HeatSettings
      mushy_melt_settings(const double              rho,
                          const double              mu,
                          const double              T0,
                          const MushyViscosityModel viscosity)
      {
        HeatSettings heat;
        heat.enabled                    = true;
        heat.initial_temperature        = T0;
        heat.melt                       = constant_material(rho, 1., 1000.);
        heat.melt.viscosity             = ThermalPropertyTable(mu);
        heat.wall.type                  = ThermalWallType::adiabatic;
        auto &sol                       = heat.solidification;
        sol.enabled                     = true;
        sol.solidus_temperature         = 500.;
        sol.liquidus_temperature        = 600.;
        sol.solvent_melting_temperature = 700.;
        sol.model                       = SolidFractionModel::lever_rule;
        sol.freeze_at_coherency         = false;
        sol.viscosity_model             = viscosity;
        return heat;
      }

      HeatSettings
      slab_settings(const double T0, const double T_w)
      {
        HeatSettings s;
        s.enabled             = true;
        s.initial_temperature = T0;
        s.melt                = constant_material(2500., 100., 1000.);
        s.wall.type           = ThermalWallType::fixed_temperature;
        s.wall.temperature    = T_w;
        return s;
      }

      std::pair<double, double>
      slab_error(const unsigned int       n,
                 const double             fo,
                 SceneCost               *cost,
                 const ThermalIntegration integration,
                 const double             implicit_tolerance)
      {
        const double T0 = 400., T_w = 300., l = 0.1;
        Strip<2>     strip(l, n, 2500.);
        HeatSettings s       = slab_settings(T0, T_w);
        s.implicit_tolerance = implicit_tolerance;
        ThermalSolver<2> solver(s, strip.h);
        solver.initialise(strip.particles);
        const double       alpha = 100. / (2500. * 1000.);
        const unsigned int steps = run_to(solver,
                                          strip.particles,
                                          strip.cells,
                                          fo * l * l / alpha,
                                          {},
                                          integration);
        if (cost)
          *cost = {strip.particles.n_particles(), steps};
        double       e_max = 0., e2 = 0.;
        unsigned int count = 0;
        for (std::size_t i = 0; i < strip.particles.n_particles(); ++i)
          if (strip.particles.kind[i] == ParticleKind::fluid)
            {
              const double x = strip.particles.position[i][0];
              const double theta =
                (strip.particles.temperature[i] - T_w) / (T0 - T_w);
              const double e =
                std::abs(theta - slab_theta(x, solver.time(), alpha, l));
              e_max = std::max(e_max, e);
              e2 += e * e;
              ++count;
            }
        return {e_max, std::sqrt(e2 / count)};
      }

      namespace
      {
        constexpr double pure_density = 2500., pure_specific_heat = 1000.,
                         pure_melting_point = 933.47;
        constexpr double celsius            = zero_celsius_in_kelvin;

        template <int dim>
        bool
        sane(const Particles<dim> &p)
        {
          for (std::size_t i = 0; i < p.n_particles(); ++i)
            if (!std::isfinite(p.temperature[i]) ||
                !std::isfinite(p.enthalpy[i]) || !(p.solid_fraction[i] >= 0.) ||
                !(p.solid_fraction[i] <= 1.))
              return false;
          return true;
        }
      } // namespace

      HeatSettings
      a356_settings(const SolidFractionModel model)
      {
        HeatSettings s;
        s.enabled                = true;
        s.initial_temperature    = 680. + celsius;
        s.melt                   = MeltProperties::from_library("A356");
        s.solidification.enabled = true;
        s.solidification.model   = model;
        s.solidification.freeze_at_coherency = true;
        return s;
      }

      MeltProperties
      pure_metal(const double k_s, const double k_l)
      {
        MeltProperties m;
        m.name    = "pure";
        m.density = pure_density;
        m.conductivity =
          ThermalPropertyTable({pure_melting_point, pure_melting_point},
                               {k_s, k_l});
        m.specific_heat = ThermalPropertyTable(pure_specific_heat);
        return m;
      }

      HeatSettings
      stefan_settings(const double L,
                      const double T_w,
                      const double T0,
                      const double k_s,
                      const double k_l)
      {
        HeatSettings s;
        s.enabled                = true;
        s.initial_temperature    = T0;
        s.melt                   = pure_metal(k_s, k_l);
        s.wall.type              = ThermalWallType::fixed_temperature;
        s.wall.temperature       = T_w;
        s.solidification.enabled = true;
        s.solidification.solidus_temperature  = pure_melting_point;
        s.solidification.liquidus_temperature = pure_melting_point;
        s.solidification.latent_heat          = L;
        s.solidification.freeze_at_coherency  = false;
        return s;
      }

      double
      solid_thickness(const Strip<2> &strip, const unsigned int n_y)
      {
        double v = 0.;
        for (std::size_t i = 0; i < strip.particles.n_particles(); ++i)
          if (strip.particles.kind[i] != ParticleKind::wall)
            v += strip.particles.mass[i] / strip.particles.density[i] *
                 strip.particles.solid_fraction[i];
        return v / (n_y * strip.dp);
      }

      std::pair<double, double>
      stefan_error(const double             St,
                   const unsigned int       n,
                   SceneCost               *cost,
                   const ThermalIntegration integration,
                   const double             implicit_tolerance)
      {
        const double rho = pure_density, c = pure_specific_heat,
                     T_m = pure_melting_point;
        const double l = 0.1, T_w = T_m - 100., k = 100.;
        const double L = c * (T_m - T_w) / St, alpha = k / (rho * c);
        const double lambda = stefan_lambda(St);
        Strip<2>     strip(l, n, rho);
        // The far end (x > l) is adiabatic: the liquid at T_m carries no
        // heat.
        for (std::size_t i = 0; i < strip.particles.n_particles(); ++i)
          if (strip.particles.position[i][0] > l)
            strip.particles.material[i] = 3;
        HeatSettings settings       = stefan_settings(L, T_w, T_m, k, k);
        settings.implicit_tolerance = implicit_tolerance;
        ThermalSolver<2> solver(settings, strip.h);
        solver.set_wall_type(3, ThermalWallType::adiabatic, 0.);
        solver.initialise(strip.particles);
        double        errors[2];
        const double  fractions[2] = {0.25, 0.5};
        unsigned long steps        = 0;
        for (int q = 0; q < 2; ++q)
          {
            const double s_exact = fractions[q] * l;
            const double t       = std::pow(s_exact / (2. * lambda), 2) / alpha;
            steps +=
              run_to(solver, strip.particles, strip.cells, t, {}, integration);
            errors[q] = solid_thickness(strip, 8) / s_exact - 1.;
          }
        if (cost)
          *cost = {strip.particles.n_particles(), steps};
        return {errors[0], errors[1]};
      }

      ChillFigures
      copper_chill_against_a356(const double             t_end,
                                const ThermalIntegration integration)
      {
        const double L = 0.04;
        Strip<2>     strip(L, 40, 2400., 8, 3, 0.5 * L, 8900.);
        HeatSettings s = a356_settings(SolidFractionModel::lever_rule);
        s.wall.type    = ThermalWallType::adiabatic;
        ThermalSolver<2> solver(s, strip.h);
        solver.set_material(
          2, EnthalpyModel(MeltProperties::from_library("CopperChill")));
        solver.initialise(strip.particles);
        auto &p = strip.particles;
        for (std::size_t i = 0; i < p.n_particles(); ++i)
          if (p.material[i] == 2)
            solver.set_temperature(p, i, 25. + celsius);
        solver.restart_ledger(p);
        ChillFigures f;
        f.T_lo    = 1e300;
        f.T_hi    = -1e300;
        f.n_steps = run_to(
          solver,
          p,
          strip.cells,
          t_end,
          [&]() {
            for (std::size_t i = 0; i < p.n_particles(); ++i)
              if (p.kind[i] != ParticleKind::wall)
                {
                  f.T_lo = std::min(f.T_lo, p.temperature[i]);
                  f.T_hi = std::max(f.T_hi, p.temperature[i]);
                }
          },
          integration);
        f.sane   = sane(p);
        f.ledger = solver.ledger().relative_imbalance();
        for (std::size_t i = 0; i < p.n_particles(); ++i)
          if (p.material[i] == 0 && p.position[i][0] > 0.5 * L - strip.dp)
            f.f_near = std::max(f.f_near, p.solid_fraction[i]);
        f.mean_solid_fraction = solver.mean_solid_fraction(p);
        return f;
      }

      FreezingRangeFigures
      narrow_freezing_range(const SolidFractionModel model, const double t_end)
      {
        Strip<2>     strip(0.05, 40, 2400.);
        HeatSettings s                        = a356_settings(model);
        s.solidification.solidus_temperature  = 600. + celsius;
        s.solidification.liquidus_temperature = 601. + celsius;
        s.initial_temperature                 = 640. + celsius;
        // Properties consistent with the 1 K range: liquid above 601 °C,
        // solid below 600 °C (A356 values).
        s.melt.conductivity =
          ThermalPropertyTable({600. + celsius, 601. + celsius}, {167., 90.});
        s.melt.specific_heat =
          ThermalPropertyTable({600. + celsius, 601. + celsius}, {963., 1100.});
        s.wall.type        = ThermalWallType::fixed_temperature;
        s.wall.temperature = 300. + celsius;
        auto &p            = strip.particles;
        for (std::size_t i = 0; i < p.n_particles(); ++i)
          if (p.position[i][0] > 0.05)
            p.material[i] = 3; // far end adiabatic
        ThermalSolver<2> solver(s, strip.h);
        solver.set_wall_type(3, ThermalWallType::adiabatic, 0.);
        solver.initialise(p);
        std::vector<double>  T_min(p.temperature);
        FreezingRangeFigures f;
        f.n_steps             = run_to(solver, p, strip.cells, t_end, [&]() {
          for (std::size_t i = 0; i < p.n_particles(); ++i)
            {
              // The rise above the running minimum (the test before the
              // move never updated its overshoot and so read 0 always).
              f.overshoot = std::max(f.overshoot, p.temperature[i] - T_min[i]);
              T_min[i]    = std::min(T_min[i], p.temperature[i]);
            }
          f.sane = f.sane && sane(p);
        });
        f.mean_solid_fraction = solver.mean_solid_fraction(p);
        return f;
      }
    } // namespace reference
  }   // namespace sph
} // namespace sphcast
