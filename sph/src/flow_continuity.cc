/**
 * @file
 * The continuity equation (seed eq. 16) with delta-SPH density diffusion
 * (Molteni 2009 or Fourtakas 2019) and the dummy walls' contribution, as a
 * symmetric pair loop, and the density update of the leapfrog step.
 */
#include "simulation_implementation.h"

#include <sphcast/sph/flow/density_diffusion_fourtakas2019.h>
#include <sphcast/sph/flow/density_diffusion_molteni2009.h>

namespace sphcast
{
  namespace sph
  {
    using namespace internal;

    // Continuity at the drifted positions with the half-step velocities,
    // then rho^{n+1} = rho^n + dt drho/dt: with the velocity half kicks
    // around it this is leapfrog for the (v, rho) acoustic pair, hence
    // symplectic and stable up to the acoustic CFL. (Evaluating continuity
    // and momentum in one loop with predicted values makes it Heun's method
    // for that pair, which amplifies acoustic modes by (omega dt)^4/8 per
    // step: a resting column was measured to blow up within 0.3 s.)
    template <int dim>
    void
    Simulation<dim>::Implementation::update_density(const double dt)
    {
      for_pair_kernel([this](const auto &W) { continuity_rates(W); });
      const std::size_t n = p.n_particles();
      // clang-format off
#pragma omp parallel for num_threads(n_threads) schedule(static)
      // clang-format on
      for (std::size_t i = 0; i < n; ++i)
        if (p.kind[i] == ParticleKind::fluid)
          p.density[i] += dt * p.density_rate[i];
    }

    // Continuity (seed eq. 16) with density diffusion, at the new positions
    // and the half-step velocities.
    template <int dim>
    template <class Kernel>
    void
    Simulation<dim>::Implementation::continuity_rates(const Kernel &W)
    {
      const double rho_ref = eos[0].reference_density();
      for_wall_model([&](const auto &wall) {
        switch (s.density_diffusion)
          {
            case DensityDiffusion::fourtakas2019:
              continuity_pass<true>(
                W,
                DensityDiffusionFourtakas2019<dim>(
                  s.delta, h, c0, eta2, rho_ref, g, s.tait_gamma),
                wall);
              break;
            case DensityDiffusion::molteni2009:
              continuity_pass<true>(
                W,
                DensityDiffusionMolteni2009<dim>(s.delta, h, c0, eta2),
                wall);
              break;
            default:
              continuity_pass<false>(
                W, DensityDiffusionMolteni2009<dim>(0., h, c0, eta2), wall);
          }
      });
    }

    // The pair loops are symmetric: each fluid pair is evaluated once (from
    // the particle that comes first in the cell list's order) and adds to
    // both particles, halving the kernel, distance and physics work of the
    // gather form; fluid-boundary pairs are gathered by the fluid particle.
    // With several threads each thread adds into its own accumulator, summed
    // in thread order afterwards: reproducible for a given thread count.
    template <int dim>
    template <bool diffuse, class Kernel, class Diffusion, class Wall>
    void
    Simulation<dim>::Implementation::continuity_pass(const Kernel    &W,
                                                     const Diffusion &dd,
                                                     const Wall      &wall)
    {
      const std::size_t n       = p.n_particles();
      const unsigned    T       = n_threads;
      const auto       &sorted  = cells.sorted_indices();
      const std::size_t f_begin = cells.group_range(0).first,
                        f_end   = cells.group_range(0).second;
      const auto &x             = p.position;
      const auto &v             = p.velocity;
      inverse_density.resize(n);
      if (T > 1)
        thread_density_rates.resize(T * n);
#pragma omp parallel num_threads(T)
      {
        double *acc = T > 1 ? thread_density_rates.data() +
                                std::size_t(omp_get_thread_num()) * n :
                              p.density_rate.data();
        // The per-particle scratch and each thread's own accumulator in
        // parallel: a serial pass over n particles is a share of the step
        // that no second thread can take. Each thread writes only its own
        // accumulator below, so no barrier is needed after the fill.
#pragma omp for schedule(static)
        for (std::size_t i = 0; i < n; ++i)
          {
            p.density_rate[i]  = 0.;
            inverse_density[i] = 1. / p.density[i];
          }
        if (T > 1)
          std::fill(acc, acc + n, 0.);
#pragma omp for schedule(static)
        for (std::size_t k = f_begin; k < f_end; ++k)
          {
            const std::size_t i     = sorted[k];
            const double      rho_i = p.density[i];
            const double      m_i   = p.mass[i];
            const double      V_i   = m_i * inverse_density[i];
            const Vec<dim>    v_i   = v[i];
            double            drho  = 0.;
            cells.for_each_later_neighbour(
              k,
              x,
              support,
              [&](const std::size_t j, const Vec<dim> &r, const double rn)
                SPHCAST_ALWAYS_INLINE {
                  const double F   = W.gradient_factor(rn, i, j);
                  const double vrF = dot(v_i - v[j], r) * F;
                  double       d_i = p.mass[j] * vrF, d_j = m_i * vrF;
                  if constexpr (diffuse)
                    {
                      const double psi =
                        dd.flux(rho_i, p.density[j], r, rn * rn, F);
                      d_i += psi * (p.mass[j] * inverse_density[j]);
                      d_j -= psi * V_i;
                    }
                  drho += d_i;
                  acc[j] += d_j;
                });
            // Walls weigh rho0 V0 like the fluid (FluidParticleTerms::
            // wall_pair_mass).
            if constexpr (Wall::in_continuity)
              {
                double sum = 0.;
                cells.for_each_neighbour_in_group(
                  i,
                  1,
                  x,
                  support,
                  [&](const std::size_t j, const Vec<dim> &r, const double rn) {
                    sum +=
                      wall.continuity(v_i, j, r, W.gradient_factor(rn, i, j));
                  });
                drho += eos[p.material[i]].reference_density() * V0 * sum;
              }
            acc[i] += drho;
          }
      }
      if (T > 1)
        {
#pragma omp parallel for num_threads(T) schedule(static)
          for (std::size_t i = 0; i < n; ++i)
            for (unsigned t = 0; t < T; ++t)
              p.density_rate[i] += thread_density_rates[t * n + i];
        }
    }

    template void
    Simulation<2>::Implementation::update_density(double);
    template void
    Simulation<3>::Implementation::update_density(double);
  } // namespace sph
} // namespace sphcast
