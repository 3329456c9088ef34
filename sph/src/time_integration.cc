/**
 * @file
 * Time integration of the flow: the adaptive step (acoustic, force and
 * viscous limits, and the modules' own) and the kick-drift-kick velocity
 * Verlet pieces that Simulation::step() runs around the rate evaluation.
 */
#include "simulation_implementation.h"

#include <sphcast/sph/time_table.h>
#include <stdexcept>

namespace sphcast
{
  namespace sph
  {
    using namespace internal;

    template <int dim>
    double
    Simulation<dim>::Implementation::stable_time_step()
    {
      const StepContext<dim> ctx = context();
      // A module that chooses its own step (the implicit heat at rest)
      // is bounded by its error control, not by the flow's largest step.
      bool own_step = false;
      for (const auto &m : modules)
        own_step = own_step || m->controls_time_step(ctx);
      double dt = s.max_time_step > 0. && !own_step ? s.max_time_step : inf;
      if (flow_active())
        {
          double            v2 = 0., a2 = 0.;
          const std::size_t n = p.n_particles();
          // clang-format off
#pragma omp parallel for num_threads(n_threads) reduction(max : v2, a2) schedule(static)
          // clang-format on
          for (std::size_t i = 0; i < n; ++i)
            if (p.kind[i] == ParticleKind::fluid ||
                p.kind[i] == ParticleKind::inlet)
              {
                v2 = std::max(v2, norm_square(p.velocity[i]));
                a2 = std::max(a2, norm_square(p.acceleration[i]));
              }
          for (const auto &pi : s.pistons)
            v2 = std::max(v2, std::pow(table_max_abs(pi.speed_table), 2));
          last_max_speed = std::sqrt(v2);
          // The smallest h of the melt sets the limits (h_min = h0 at fixed
          // h).
          const double h = h_min;
          dt = std::min(dt, s.cfl_acoustic * h / (c0 + std::sqrt(v2)));
          if (a2 > 0.)
            dt = std::min(dt, s.cfl_force * std::sqrt(h / std::sqrt(a2)));
          // Cleary's term is central: besides mu lap(v) it carries the
          // longitudinal part 2 grad(div v), so compressive modes diffuse
          // 3 xi/(d+2) times faster than shear ones. Without this factor a
          // Poiseuille channel at 0.125 h^2/nu drifts away from the solution
          // (L2 error 93 % at t = L^2/nu; 0.66 % with it).
          const double stiffness = s.viscosity == ViscosityModel::cleary1998 ?
                                     3. * xi / (dim + 2.) :
                                     1.;
          if (s.viscosity != ViscosityModel::none && p.viscosity.empty())
            for (std::size_t m = 0; m < mu.size(); ++m)
              if (mu[m] > 0.)
                dt =
                  std::min(dt,
                           s.cfl_viscous * h * h * eos[m].reference_density() /
                             (mu[m] * stiffness));
          // Per-particle viscosity (mushy melt): the largest kinematic
          // viscosity of the moving particles sets the limit.
          if (s.viscosity != ViscosityModel::none && !p.viscosity.empty())
            {
              double nu_max = 0.;
              // clang-format off
#pragma omp parallel for num_threads(n_threads) reduction(max : nu_max) schedule(static)
              // clang-format on
              for (std::size_t i = 0; i < n; ++i)
                if (p.kind[i] == ParticleKind::fluid)
                  nu_max = std::max(nu_max, p.viscosity[i] / p.density[i]);
              if (nu_max > 0.)
                dt = std::min(dt, s.cfl_viscous * h * h / (nu_max * stiffness));
            }
        }
      for (const auto &m : modules)
        dt = std::min(dt, m->max_time_step(ctx));
      if (!(dt < inf))
        throw std::logic_error(
          "Simulation::step: no physics limits the time step; "
          "set Flow/Maximum time step");
      return dt;
    }

    // Kick-drift-kick: v^{n+1/2} = v^n + dt/2 a^n, x^{n+1} = x^n +
    // dt v^{n+1/2}; rho^{n+1} from continuity at (x^{n+1}, v^{n+1/2});
    // a^{n+1} at (x^{n+1}, rho^{n+1}, v^{n+1/2}); v^{n+1} = v^{n+1/2} +
    // dt/2 a^{n+1}. The viscous term sees the half-step velocity, a
    // first-order lag in a term that only dissipates.
    template <int dim>
    void
    Simulation<dim>::Implementation::kick_and_drift(const double dt)
    {
      const std::size_t n = p.n_particles();
#pragma omp parallel for num_threads(n_threads) schedule(static)
      for (std::size_t i = 0; i < n; ++i)
        {
          if (p.kind[i] == ParticleKind::fluid)
            {
              p.velocity[i] += (0.5 * dt) * p.acceleration[i];
              p.position[i] += dt * p.velocity[i];
            }
          else if (p.kind[i] == ParticleKind::inlet)
            p.position[i] += dt * p.velocity[i];
        }
    }

    template <int dim>
    void
    Simulation<dim>::Implementation::wrap_periodic()
    {
      const std::size_t n = p.n_particles();
      for (int d = 0; d < dim; ++d)
        if (s.periodic[d])
          {
            const double lo = s.domain.lower[d], L = s.domain.upper[d] - lo;
            for (std::size_t i = 0; i < n; ++i)
              p.position[i][d] -= L * std::floor((p.position[i][d] - lo) / L);
          }
    }

    // Past Flow/End time the melt rests: what motion was left (the settled
    // pool's acoustic jitter) is dropped, so that advection does not
    // continue in the thermal fields' outputs. The cell list is built once
    // more on the final positions, then kept.
    template <int dim>
    void
    Simulation<dim>::Implementation::bring_to_rest()
    {
      const std::size_t n = p.n_particles();
      for (std::size_t i = 0; i < n; ++i)
        if (p.kind[i] == ParticleKind::fluid ||
            p.kind[i] == ParticleKind::inlet)
          {
            p.velocity[i]     = Vec<dim>();
            p.acceleration[i] = Vec<dim>();
          }
    }

    template <int dim>
    void
    Simulation<dim>::Implementation::final_kick(const double dt)
    {
      const std::size_t m = p.n_particles();
#pragma omp parallel for num_threads(n_threads) schedule(static)
      for (std::size_t i = 0; i < m; ++i)
        if (p.kind[i] == ParticleKind::fluid)
          p.velocity[i] += (0.5 * dt) * p.acceleration[i];
    }

    template double
    Simulation<2>::Implementation::stable_time_step();
    template void
    Simulation<2>::Implementation::kick_and_drift(double);
    template void
    Simulation<2>::Implementation::wrap_periodic();
    template void
    Simulation<2>::Implementation::bring_to_rest();
    template void
    Simulation<2>::Implementation::final_kick(double);
    template double
    Simulation<3>::Implementation::stable_time_step();
    template void
    Simulation<3>::Implementation::kick_and_drift(double);
    template void
    Simulation<3>::Implementation::wrap_periodic();
    template void
    Simulation<3>::Implementation::bring_to_rest();
    template void
    Simulation<3>::Implementation::final_kick(double);
  } // namespace sph
} // namespace sphcast
