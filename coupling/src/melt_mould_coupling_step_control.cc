/**
 * @file
 * The coupling's step control (MeltMouldCoupling): the error estimate and
 * the stiffness of a coupling step just taken, the loop's stiffness from
 * the mould's response, and the next step's K and scheme
 * (docs/model.md, Sub-stepping).
 */
#include <algorithm>
#include <cmath>
#include <limits>
#include <sphcast/common/section_timer.h>
#include <sphcast/coupling/melt_mould_coupling.h>

namespace sphcast
{
  namespace coupling
  {
    template <int dim>
    std::vector<double>
    MeltMouldCoupling<dim>::assess_step(const std::vector<double> &T_start,
                                        const std::vector<double> &T_wall_start,
                                        const double               dt,
                                        const bool                 implicit,
                                        const unsigned int         n_taken,
                                        std::vector<double>       &wall_change)
    {
      const std::vector<double> T_end = mould.sample_temperatures();
      const std::size_t         n     = T_end.size();
      std::vector<double>       change(n), Q(n, 0.), G(n, 0.);
      for (std::size_t s = 0; s < n; ++s)
        change[s] = T_end[s] - T_start[s];
      const sph::Particles<dim> &p    = sim.particles();
      const auto                &heat = exchange_module->accumulated_heat();
      const auto &conductance = exchange_module->accumulated_conductance();
      double      Q_max       = 0.;
      for (std::size_t i = 0; i < p.n_particles(); ++i)
        {
          const long s = sample_of(p, i);
          if (s < 0)
            continue;
          Q[s]  = heat[i];
          G[s]  = conductance[i];
          Q_max = std::max(Q_max, std::abs(heat[i]));
        }
      // Per cavity-wall sample the melt touched, with dT its change over
      // the step:
      //  - the stiffness sigma = dT G / Q: the heat Q crossed under the
      //    driving difference Q / G, of which the mould closed dT;
      //  - the staggered scheme's lag: the melt saw the start's temperature,
      //    a midpoint rule would have seen dT/2 more and moved sigma dT/2
      //    less heat per kelvin of mould response: error sigma |dT| / 2;
      //  - the step's own time error (both schemes, the FEM step backward
      //    Euler in the load): half the second difference of the sample's
      //    history, |dT - (dt/dt_prev) dT_prev| / 2; at a first contact
      //    (dT_prev = 0) that is dT / 2, which keeps the onset resolved.
      // Both are second order in the step.
      const double ratio   = last_step_length > 0. ? dt / last_step_length : 0.;
      const bool   history = last_change.size() == n && ratio > 0.;
      double       sigma = 0., error = 0., flux_error = 0.;
      bool         measured  = false;
      const bool   predicted = settings.sph_steps_per_coupling_step == 0;
      for (std::size_t s = 0; s < n; ++s)
        {
          if (Q[s] == 0.)
            continue;
          double e = 0.;
          // Where the heat drove the change: a sizeable share of the
          // step's heat, under a driving difference Q / G of at least
          // 1e-3 Delta T (a melt already at the mould's temperature moves
          // no heat, and the mould's own conduction moves the sample).
          if (std::abs(Q[s]) >= 1e-2 * Q_max && Q[s] * change[s] > 0. &&
              std::abs(Q[s]) >= 1e-3 * delta_T_ref * G[s])
            {
              const double sigma_s = change[s] * G[s] / Q[s];
              sigma                = std::max(sigma, sigma_s);
              measured             = true;
              if (!implicit)
                {
                  e += 0.5 * sigma_s * std::abs(change[s]);
                  // The heat flux's own error: what the melt saw missed
                  // the step's midpoint by half the second difference (by
                  // half the change without the predictor), against the
                  // driving difference Q / G. Behind sand that difference
                  // is a few tens of kelvin while the wall sits near the
                  // melt's temperature: a lag well inside the tolerance on
                  // Delta T is a large share of the flux (16 % at
                  // dp = 0.25 mm without this term).
                  const double missed =
                    0.5 * std::abs(change[s] - (history && predicted ?
                                                  ratio * last_change[s] :
                                                  0.));
                  flux_error = std::max(flux_error, missed * G[s] / Q[s]);
                }
            }
          e +=
            0.5 * std::abs(change[s] - (history ? ratio * last_change[s] : 0.));
          error = std::max(error, e);
        }
      // The cavity wall itself (the interface points, where the heat goes
      // and where the peak die temperature is read): the wall particles sit
      // dp/2 to 5dp/2 deep and, behind sand, hardly move in the first
      // steps while the surface jumps by tens of kelvin.
      wall_change = mould.interface_temperatures();
      for (std::size_t q = 0; q < wall_change.size(); ++q)
        wall_change[q] -= T_wall_start[q];
      const bool wall_history = last_wall_change.size() == wall_change.size();
      for (std::size_t q = 0; q < wall_change.size(); ++q)
        if (last_point_heat[q] != 0.)
          {
            const double d = wall_change[q];
            error          = std::max(error,
                             0.5 * std::abs(d - (history && wall_history ?
                                                            ratio * last_wall_change[q] :
                                                            0.)));
          }
      // The loop's own stiffness, where K or the scheme is chosen here.
      if (settings.sph_steps_per_coupling_step == 0 ||
          settings.scheme == CouplingScheme::automatic)
        {
          const double sigma_loop = loop_stiffness(dt);
          if (sigma_loop > 0.)
            {
              sigma    = std::max(sigma, sigma_loop);
              measured = true;
            }
        }
      last_step_exchanged = Q_max > 0.;
      last_error          = std::max(error / delta_T_ref, flux_error);
      // Near equilibrium no sample has a driving difference to measure
      // the stiffness by; it is the mould's and the contact's, not the
      // difference's: keep the last one, per SPH step, at this step's length.
      if (!measured && last_steps_taken > 0)
        sigma = last_sigma / last_steps_taken * std::max(1u, n_taken);
      last_sigma = sigma;
      return change;
    }

    template <int dim>
    double
    MeltMouldCoupling<dim>::loop_stiffness(const double dt)
    {
      // A change eps of the mould temperature the melt sees for a step
      // changes the heat each wall sample s exchanges by -G_s eps at most
      // (G_s its conductance to the melt integrated over the step); the
      // mould's answer to that heat, within the same step, changes what the
      // melt sees by sum_s G_s z_s / sum_s G_s eps, z the sample response
      // to the load G. A staggered scheme feeds that answer back one step
      // later: beyond a gain of one it rings (the Dirichlet-Neumann
      // instability of partitioned heat transfer). Within a long step the
      // melt near the wall follows the wall, so the melt's heat answers as
      // a half-space of effusivity e would, with Y = 2 e A sqrt(dt / pi)
      // joules per kelvin over the wetted area A, in series with G: the
      // gain tends to about e_melt / e_mould, above one for a metal on
      // steel or sand, while the samples' own change (the other stiffness
      // measure) stays small where the surface is near steady.
      const sph::Particles<dim> &p = sim.particles();
      const auto                &G = exchange_module->accumulated_conductance();
      const auto                &k_melt = thermal->solver().last_conductivity();
      const bool                 melt_k = k_melt.size() == p.n_particles();
      std::vector<double>        G_sample(wall_ids.size(), 0.);
      double                     G_total = 0., G_melt = 0., e_sum = 0.;
      for (std::size_t i = 0; i < p.n_particles(); ++i)
        {
          if (!(G[i] > 0.))
            continue;
          const long s = sample_of(p, i);
          if (s >= 0)
            {
              G_sample[s] = G[i];
              G_total += G[i];
            }
          else if (melt_k && !exchange_module->is_mould_wall(p, i))
            {
              // The melt's capacity along its own T(H), latent heat
              // included: a mushy layer takes heat as a larger capacity.
              const sph::EnthalpyModel &model = thermal->solver().model(p, i);
              const double              T     = p.temperature[i];
              const double              c =
                model.enthalpy(T + 0.5) - model.enthalpy(T - 0.5);
              e_sum += G[i] * std::sqrt(k_melt[i] * p.density[i] * c);
              G_melt += G[i];
            }
        }
      if (!(G_total > 0.) || !(G_melt > 0.) || !(dt > 0.))
        return 0.;
      const std::vector<double> G_point = collect_interface_heat(p, G);
      // sigma is compared with 1/2 and 1/4: the response to 1e-4 of the
      // load (AMG-CG, 3-5 iterations fewer than the step's 1e-10) changes
      // it far below that.
      SectionTimer::Scope       timer("coupling_response");
      const std::vector<double> z = mould.sample_response(G_point, 1e-4);
      if (z.size() != G_sample.size())
        return 0.;
      double zG = 0.;
      for (std::size_t s = 0; s < z.size(); ++s)
        zG += G_sample[s] * z[s];
      double      area = 0.;
      const auto &w    = mould.interface_weights();
      for (std::size_t q = 0; q < w.size(); ++q)
        if (G_point[q] > 0.)
          area += w[q];
      const double Y = 2. * e_sum / G_melt * area * std::sqrt(dt / M_PI);
      return zG / G_total * Y / (Y + G_total);
    }

    template <int dim>
    void
    MeltMouldCoupling<dim>::choose_next_step(const unsigned int n_taken,
                                             const bool         implicit,
                                             const double       dt)
    {
      if (settings.sph_steps_per_coupling_step > 0)
        current_sub_steps = settings.sph_steps_per_coupling_step;
      else
        {
          // Second-order estimate: K scales with sqrt(tol / error), with a
          // safety factor, at most doubled and at least a fifth.
          const double tol = settings.interface_tolerance;
          const double factor =
            last_error > 0. ? std::sqrt(0.8 * tol / last_error) : 2.;
          // Before the melt touches the mould there is nothing to
          // resolve: the step doubles (and ends at the first contact,
          // advance_with()).
          const double K =
            std::max(1u, n_taken) *
            (!last_step_exchanged ? 2. : std::min(2., std::max(0.2, factor)));
          const double K_max =
            settings.max_sph_steps_per_coupling_step > 0 ?
              double(settings.max_sph_steps_per_coupling_step) :
              double(std::numeric_limits<unsigned int>::max() / 2);
          current_sub_steps = static_cast<unsigned int>(
            std::min<double>(K_max, std::max(1., std::round(K))));
          // One implicit heat step per coupling step: the same rule sets
          // its length (none while nothing is exchanged: the heat's own).
          step_length_limit = !last_step_exchanged || !(dt > 0.) ?
                                std::numeric_limits<double>::infinity() :
                                dt * std::min(2., std::max(0.2, factor));
        }
      if (settings.scheme != CouplingScheme::automatic)
        {
          current_implicit =
            settings.scheme == CouplingScheme::implicit_fixed_point;
          return;
        }
      // The stiffness grows with the step, about linearly at most (as the
      // square root behind a thick mould). A perturbation p of the samples,
      // of which a share a in [0, 1] survives a step of the mould's own
      // conduction, comes back as p+ = (a - sigma) p where the melt sees
      // the step's start (a fixed K): stable below sigma = 1 + a, and the
      // mould overshoots the difference beyond sigma = 1. With K chosen
      // here the melt sees the midpoint extrapolated from the last change,
      // which feeds the ringing back once more:
      // p+ = (a - 3 sigma / 2) p + sigma p- / 2, stable below
      // sigma = (1 + a) / 2, so below 1/2 whatever a. (Measured: the H13
      // half-space at dp = 0.25 mm rings when held at 0.7 and is smooth at
      // 0.5, docs/verification.md.) The implicit scheme is stable beyond
      // but redoes the SPH steps every iteration (3-8), so where a shorter
      // staggered step is possible that is cheaper: with K chosen by the
      // coupling, the staggered step is held below sigma = 1/2 and the
      // implicit scheme taken where even one SPH step is stiffer (back
      // below 1/4); with a fixed K, implicit where that K passes 1 (back
      // below 1/2).
      const double n     = std::max(1u, n_taken);
      const bool   fixed = settings.sph_steps_per_coupling_step > 0;
      const double hold  = fixed ? 1. : 0.5;
      const double sigma_ref =
        fixed ? last_sigma * current_sub_steps / n : last_sigma / n;
      if (!implicit && sigma_ref > hold)
        current_implicit = true;
      else if (implicit && sigma_ref < 0.5 * hold)
        current_implicit = false;
      else
        current_implicit = implicit;
      if (!fixed && !current_implicit && last_sigma > 0.)
        step_length_limit = std::min(step_length_limit, hold * dt / last_sigma);
      if (!fixed && !current_implicit && last_sigma > 0.)
        current_sub_steps =
          std::max(1u,
                   std::min(current_sub_steps,
                            static_cast<unsigned int>(
                              std::floor(hold * n / last_sigma))));
    }


#define SPHCAST_INSTANTIATE(dim)                                         \
  template std::vector<double> MeltMouldCoupling<dim>::assess_step(      \
    const std::vector<double> &,                                         \
    const std::vector<double> &,                                         \
    double,                                                              \
    bool,                                                                \
    unsigned int,                                                        \
    std::vector<double> &);                                              \
  template double MeltMouldCoupling<dim>::loop_stiffness(double);        \
  template void   MeltMouldCoupling<dim>::choose_next_step(unsigned int, \
                                                         bool,         \
                                                         double);
    SPHCAST_INSTANTIATE(2)
    SPHCAST_INSTANTIATE(3)
#undef SPHCAST_INSTANTIATE
  } // namespace coupling
} // namespace sphcast
