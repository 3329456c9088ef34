/**
 * @file
 * The momentum equation (seed eq. 17): the equation of state, the
 * symmetric pressure term and Cleary (1998) or Morris (1997) viscosity
 * between fluid particles, the wall model's fluid-wall pair term (see
 * Implementation::for_wall_model()), gravity; and the order of the passes
 * that evaluate the accelerations.
 */
#include "simulation_implementation.h"

namespace sphcast
{
  namespace sph
  {
    using namespace internal;

    template <int dim>
    void
    Simulation<dim>::Implementation::evaluate_accelerations()
    {
      const std::size_t n = p.n_particles();
#pragma omp parallel for num_threads(n_threads) schedule(static)
      for (std::size_t i = 0; i < n; ++i)
        if (p.kind[i] == ParticleKind::fluid)
          p.pressure[i] = eos[p.material[i]].pressure(p.density[i]);
      const bool shepard_now =
        s.shepard_interval > 0 && steps > 0 && steps % s.shepard_interval == 0;
      const bool summation_now = s.interior_summation_interval > 0 &&
                                 steps > 0 &&
                                 steps % s.interior_summation_interval == 0;
      if (shepard_now)
        shepard_pass();
      if (summation_now)
        interior_summation_pass();
      extrapolate_boundary();
      for_pair_kernel([this](const auto &W) { momentum_rates(W); });
    }

    // Momentum (seed eq. 17): symmetric pressure term, viscosity, walls,
    // gravity; symmetric pair loop as continuity_pass(). The per-particle
    // scratch first, which the wall model's pair term reads too.
    template <int dim>
    template <class Kernel>
    void
    Simulation<dim>::Implementation::momentum_rates(const Kernel &W)
    {
      const std::size_t n = p.n_particles();
      const unsigned    T = n_threads;
      inverse_density.resize(n);
      pressure_over_density2.resize(n);
      thread_accelerations.resize(T > 1 ? T * n : 0);
      // In parallel, each thread zeroing its own accumulator (continuity
      // says why).
      // clang-format off
#pragma omp parallel num_threads(T)
      // clang-format on
      {
        Vec<dim> *acc = T > 1 ? thread_accelerations.data() +
                                  std::size_t(omp_get_thread_num()) * n :
                                nullptr;
#pragma omp for schedule(static)
        for (std::size_t i = 0; i < n; ++i)
          {
            inverse_density[i] = 1. / p.density[i];
            pressure_over_density2[i] =
              p.pressure[i] * inverse_density[i] * inverse_density[i];
            p.acceleration[i] = Vec<dim>();
          }
        if (acc)
          std::fill(acc, acc + n, Vec<dim>());
      }
      for_wall_model([&](const auto &wall) { momentum_pass(W, wall); });
    }

    // The fluid pairs' pressure and viscosity, the fluid-wall pairs of the
    // wall model @p wall (its add() hook), gravity.
    template <int dim>
    template <class Kernel, class Wall>
    void
    Simulation<dim>::Implementation::momentum_pass(const Kernel &W,
                                                   const Wall   &wall)
    {
      const std::size_t              n = p.n_particles();
      const ViscosityCleary1998<dim> cleary(xi, eta2);
      const ViscosityMorris1997<dim> morris(eta2);
      const ViscosityModel           visc            = s.viscosity;
      const bool                     per_particle_mu = !p.viscosity.empty();
      const bool   uniform_mu = !per_particle_mu && mu.size() == 1;
      const double mu_ij_uniform =
        uniform_mu && mu[0] > 0. ? 4. * mu[0] * mu[0] / (mu[0] + mu[0]) : 0.;
      const unsigned    T        = n_threads;
      const auto       &sorted   = cells.sorted_indices();
      const std::size_t f_begin  = cells.group_range(0).first,
                        f_end    = cells.group_range(0).second;
      const auto &x              = p.position;
      const auto &v              = p.velocity;
      const auto &ir             = inverse_density;
      const auto &prr            = pressure_over_density2;
      std::size_t pairs          = 0;
      double      contact_energy = 0.;
      // clang-format off
#pragma omp parallel num_threads(T) reduction(+ : pairs, contact_energy)
      // clang-format on
      {
        Vec<dim> *acc = T > 1 ? thread_accelerations.data() +
                                  std::size_t(omp_get_thread_num()) * n :
                                p.acceleration.data();
#pragma omp for schedule(static)
        for (std::size_t k = f_begin; k < f_end; ++k)
          {
            const std::size_t i     = sorted[k];
            const double      rho_i = p.density[i];
            const double      P_i   = prr[i];
            const double      ir_i  = ir[i];
            const double      m_i   = p.mass[i];
            const Vec<dim>    v_i   = v[i];
            const double      mu_i =
              per_particle_mu ? p.viscosity[i] : mu[p.material[i]];
            // Wall pair mass rho0 V0 (FluidParticleTerms::wall_pair_mass).
            const double m0_i = eos[p.material[i]].reference_density() * V0;
            Vec<dim>     a;
            std::size_t  local_pairs = 0;
            cells.for_each_later_neighbour(
              k,
              x,
              support,
              [&](const std::size_t j, const Vec<dim> &r, const double rn)
                SPHCAST_ALWAYS_INLINE {
                  local_pairs += 2; // the pair i-j seen from both sides
                  const double F   = W.gradient_factor(rn, i, j);
                  const double m_j = p.mass[j];
                  // i gains -m_j c r (+ m_j s v_ij), j gains m_i c r (- ...).
                  double         c    = (P_i + prr[j]) * F;
                  const Vec<dim> v_ij = v_i - v[j];
                  if (visc == ViscosityModel::cleary1998)
                    {
                      double mu_ij = mu_ij_uniform;
                      if (!uniform_mu)
                        {
                          const double mu_j = per_particle_mu ?
                                                p.viscosity[j] :
                                                mu[p.material[j]];
                          mu_ij             = mu_i + mu_j > 0. ?
                                                4. * mu_i * mu_j / (mu_i + mu_j) :
                                                0.;
                        }
                      c -= cleary.pair_factor(
                        v_ij, r, rn * rn, ir_i * ir[j], mu_ij, F);
                    }
                  Vec<dim> f = c * r;
                  if (visc == ViscosityModel::morris1997)
                    {
                      const double mu_j =
                        per_particle_mu ? p.viscosity[j] : mu[p.material[j]];
                      f -= morris.pair_factor(rn * rn,
                                              ir_i * ir[j],
                                              mu_i + mu_j,
                                              F) *
                           v_ij;
                    }
                  a -= m_j * f;
                  acc[j] += m_i * f;
                });
            const FluidParticleTerms<dim> fi{
              rho_i, ir_i, P_i, m_i, m0_i, mu_i, v_i};
            cells.for_each_neighbour_in_group(
              i,
              1,
              x,
              support,
              [&](const std::size_t j, const Vec<dim> &r, const double rn) {
                ++local_pairs;
                const double F  = W.gradient_factor(rn, i, j);
                const double r2 = rn * rn;
                wall.add(fi, j, r, rn, r2, F, a, contact_energy);
              });
            acc[i] += a;
            pairs += local_pairs;
          }
      }
#pragma omp parallel for num_threads(T) schedule(static)
      for (std::size_t i = 0; i < n; ++i)
        if (p.kind[i] == ParticleKind::fluid)
          {
            for (unsigned t = 0; t < T && T > 1; ++t)
              p.acceleration[i] += thread_accelerations[t * n + i];
            p.acceleration[i] += g;
          }
      interactions        = pairs;
      wall_contact_energy = contact_energy;
    }

    template void
    Simulation<2>::Implementation::evaluate_accelerations();
    template void
    Simulation<3>::Implementation::evaluate_accelerations();
  } // namespace sph
} // namespace sphcast
