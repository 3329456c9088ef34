// Lattice scenes and analytic references for the SPH heat and
// solidification tests (tests/sph/heat_*.cc, enthalpy_*.cc,
// solidification_*.cc).
#ifndef sphcast_tests_sph_heat_test_scenes_h
#define sphcast_tests_sph_heat_test_scenes_h

#include <algorithm>
#include <cmath>
#include <functional>
#include <sphcast/sph/neighbour_search.h>
#include <sphcast/sph/particles.h>
#include <sphcast/sph/thermal_solver.h>
#include <stdexcept>

namespace sphcast
{
  namespace sph
  {
    namespace heat_test
    {
      constexpr double pi = 3.14159265358979323846;

      /// h/dp of every test: the lattice moment of the cubic spline
      /// conduction sum is 0.99984 there (1 in the continuum).
      constexpr double h_over_dp = 1.3;

      /**
       * A 1D-like strip of @p n_x particles across [0, length] in x,
       * @p n_y (and n_z in 3D) particles in the periodic transverse
       * directions, and @p n_wall wall layers beyond each end (material 1).
       * Melt particles have material 0 (or 2 for x > @p split, the second
       * material of a composite wall, when split < length).
       */
      template <int dim>
      struct Strip
      {
        Particles<dim> particles;
        CellList<dim>  cells;
        double         dp;
        double         h;
        double         length;

        Strip(const double       length,
              const unsigned int n_x,
              const double       density,
              const unsigned int n_y      = 8,
              const unsigned int n_wall   = 3,
              const double       split    = 1e300,
              const double       density2 = 0.)
          : dp(length / n_x)
          , h(h_over_dp * length / n_x)
          , length(length)
        {
          particles.heat_enabled = true;
          const int n_z          = dim == 3 ? static_cast<int>(n_y) : 1;
          for (int k = 0; k < n_z; ++k)
            for (unsigned int j = 0; j < n_y; ++j)
              for (int i = -static_cast<int>(n_wall);
                   i < static_cast<int>(n_x + n_wall);
                   ++i)
                {
                  Vec<dim> x;
                  x[0] = (i + 0.5) * dp;
                  x[1] = (j + 0.5) * dp;
                  if constexpr (dim == 3)
                    x[2] = (k + 0.5) * dp;
                  const bool   wall   = i < 0 || i >= static_cast<int>(n_x);
                  const bool   second = !wall && x[0] > split;
                  const double rho    = second ? density2 : density;
                  particles.add(x,
                                Vec<dim>(),
                                rho,
                                rho * std::pow(dp, dim),
                                wall ? ParticleKind::wall : ParticleKind::fluid,
                                wall ? 1 : (second ? 2 : 0));
                }
          for (int d = 1; d < dim; ++d)
            cells.set_periodicity(d, 0., n_y * dp);
          cells.build(particles.position, 2. * h);
        }
      };

      /**
       * A square (cube) of @p n particles a side over [0, length]^dim with
       * @p n_wall wall layers all around (material 1).
       */
      template <int dim>
      struct Box
      {
        Particles<dim> particles;
        CellList<dim>  cells;
        double         dp;
        double         h;
        double         length;

        Box(const double       length,
            const unsigned int n,
            const double       density,
            const unsigned int n_wall = 3)
          : dp(length / n)
          , h(h_over_dp * length / n)
          , length(length)
        {
          particles.heat_enabled = true;
          const int lo           = -static_cast<int>(n_wall);
          const int hi           = static_cast<int>(n + n_wall);
          const int kz           = dim == 3 ? hi : lo + 1;
          for (int k = lo; k < kz; ++k)
            for (int j = lo; j < hi; ++j)
              for (int i = lo; i < hi; ++i)
                {
                  Vec<dim> x;
                  x[0]      = (i + 0.5) * dp;
                  x[1]      = (j + 0.5) * dp;
                  bool wall = i < 0 || j < 0 || i >= static_cast<int>(n) ||
                              j >= static_cast<int>(n);
                  if constexpr (dim == 3)
                    {
                      x[2] = (k + 0.5) * dp;
                      wall = wall || k < 0 || k >= static_cast<int>(n);
                    }
                  particles.add(x,
                                Vec<dim>(),
                                density,
                                density * std::pow(dp, dim),
                                wall ? ParticleKind::wall : ParticleKind::fluid,
                                wall ? 1 : 0);
                }
          cells.build(particles.position, 2. * h);
        }
      };

      /// Step @p solver to @p t_end [s] at its stable step, landing on
      /// t_end exactly; returns the number of steps. @p after_step is
      /// called after every step.
      template <int dim>
      unsigned int
      run_to(ThermalSolver<dim>          &solver,
             Particles<dim>              &particles,
             const CellList<dim>         &cells,
             const double                 t_end,
             const std::function<void()> &after_step = {})
      {
        unsigned int n_steps = 0;
        while (solver.time() < t_end * (1. - 1e-14))
          {
            const double dt = std::min(solver.time_step_limit(particles),
                                       t_end - solver.time());
            solver.advance(particles, cells, dt);
            ++n_steps;
            if (after_step)
              after_step();
          }
        return n_steps;
      }

      /// Slab series of DESIGN.md §3: theta(x, t) for theta(x, 0) = 1,
      /// theta(0) = theta(l) = 0 [-].
      inline double
      slab_theta(const double x,
                 const double t,
                 const double alpha,
                 const double l)
      {
        double s = 0.;
        for (int n = 1; n < 2001; n += 2)
          {
            const double e = std::exp(-n * n * pi * pi * alpha * t / (l * l));
            s += 4. / (n * pi) * std::sin(n * pi * x / l) * e;
            if (e < 1e-17)
              break;
          }
        return s;
      }

      /// Root of the increasing function @p f on [a, b] by bisection to
      /// machine precision.
      inline double
      bisect(const std::function<double(double)> &f, double a, double b)
      {
        double fa = f(a);
        if (fa * f(b) > 0.)
          throw std::runtime_error("bisect: no sign change");
        for (int it = 0; it < 200 && b - a > 1e-15 * std::abs(b); ++it)
          {
            const double m  = 0.5 * (a + b);
            const double fm = f(m);
            if ((fm > 0.) == (fa > 0.))
              {
                a  = m;
                fa = fm;
              }
            else
              b = m;
          }
        return 0.5 * (a + b);
      }

      /// One-phase Stefan: lambda of sqrt(pi) l exp(l^2) erf(l) = St.
      inline double
      stefan_lambda(const double St)
      {
        return bisect(
          [St](const double l) {
            return std::sqrt(pi) * l * std::exp(l * l) * std::erf(l) - St;
          },
          1e-8,
          3.);
      }

      /**
       * Two-phase Neumann (DESIGN.md §3): lambda of
       * `exp(-l^2)/erf(l) - (k_l/k_s) nu (T0-T_m)/(T_m-T_w)
       *  exp(-l^2 nu^2)/erfc(l nu) = l L sqrt(pi)/(c_s (T_m-T_w))`,
       * `nu = sqrt(alpha_s/alpha_l)`.
       */
      inline double
      neumann_lambda(const double k_s,
                     const double k_l,
                     const double alpha_s,
                     const double alpha_l,
                     const double c_s,
                     const double L,
                     const double T0,
                     const double T_m,
                     const double T_w)
      {
        const double nu = std::sqrt(alpha_s / alpha_l);
        // Decreasing in l; negate for bisect's sign convention.
        return bisect(
          [=](const double l) {
            return -(std::exp(-l * l) / std::erf(l) -
                     (k_l / k_s) * nu * (T0 - T_m) / (T_m - T_w) *
                       std::exp(-l * l * nu * nu) / std::erfc(l * nu) -
                     l * L * std::sqrt(pi) / (c_s * (T_m - T_w)));
          },
          1e-6,
          3.);
      }
    } // namespace heat_test
  }   // namespace sph
} // namespace sphcast

#endif
