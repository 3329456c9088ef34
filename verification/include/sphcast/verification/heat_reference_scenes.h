// Lattice scenes and analytic references of the SPH heat and
// solidification checks, shared by the tests (tests/sph/heat_*.cc,
// solidification_*.cc) and `sphcast bench` (apps/benchmarks.cc): one
// definition of every scene. Implementations in
// verification/src/heat_reference_scenes.cc.
#ifndef sphcast_sph_heat_reference_scenes_h
#define sphcast_sph_heat_reference_scenes_h

#include <algorithm>
#include <cmath>
#include <functional>
#include <sphcast/sph/heat/thermal_solver.h>
#include <sphcast/sph/neighbour_search.h>
#include <sphcast/sph/particles.h>
#include <stdexcept>
#include <utility>

namespace sphcast
{
  namespace sph
  {
    namespace reference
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
             const std::function<void()> &after_step = {},
             const ThermalIntegration     integration =
               ThermalIntegration::explicit_euler)
      {
        unsigned int n_steps = 0;
        const bool implicit = integration == ThermalIntegration::implicit_euler;
        while (solver.time() < t_end * (1. - 1e-14))
          {
            const double dt =
              std::min(implicit ? solver.implicit_time_step(particles) :
                                  solver.time_step_limit(particles),
                       t_end - solver.time());
            if (implicit)
              solver.solve_implicit(particles, cells, dt);
            solver.advance(particles, cells, dt);
            ++n_steps;
            if (after_step)
              after_step();
          }
        return n_steps;
      }

      /// Slab series (docs/model.md, Verification references): theta(x, t)
      /// for theta(x, 0) = 1, theta(0) = theta(l) = 0 [-].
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
       * Two-phase Neumann (docs/model.md, Verification references): lambda of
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

      /// What a reference run cost: particles (walls included) and steps.
      struct SceneCost
      {
        std::size_t   n_particles = 0;
        unsigned long n_steps     = 0;
      };

      /// A material of constant density [kg/m^3], conductivity [W/(m K)]
      /// and specific heat [J/(kg K)].
      MeltProperties
      constant_material(double rho, double k, double c);

      /**
       * A mushy melt of constant properties (density @p rho [kg/m^3],
       * 1 W/(m K), 1000 J/(kg K), viscosity @p mu [Pa s]) at @p T0 [K],
       * solidifying between 500 K and 600 K by the lever rule with the
       * solvent melting at 700 K (f_s = 2 (600 - T)/(700 - T)), not frozen
       * at coherency, mushy viscosity by @p viscosity, adiabatic walls: a
       * uniform temperature stays put, and so do f_s and the viscosity.
       */
      HeatSettings
      mushy_melt_settings(double              rho,
                          double              mu,
                          double              T0,
                          MushyViscosityModel viscosity);

      /// The slab's heat settings: constant material (2500 kg/m^3,
      /// 100 W/(m K), 1000 J/(kg K)) at @p T0 [K], walls held at @p T_w [K].
      HeatSettings
      slab_settings(double T0, double T_w);

      /**
       * Slab conduction (docs/model.md, Verification references): a strip of @p
       * n particles across l = 0.1 m, from 400 K with walls at 300 K, run to
       * alpha t/l^2 =
       * @p fo. Returns the max and the L2 error of theta [-]; fills @p cost
       * when given.
       */
      std::pair<double, double>
      slab_error(
        unsigned int       n,
        double             fo,
        SceneCost         *cost        = nullptr,
        ThermalIntegration integration = ThermalIntegration::explicit_euler,
        double             implicit_tolerance = 7.5e-4);

      /// A pure metal (2500 kg/m^3, 1000 J/(kg K), melting at 933.47 K) with
      /// conductivity @p k_s below and @p k_l above the melting point
      /// [W/(m K)].
      MeltProperties
      pure_metal(double k_s, double k_l);

      /// Heat settings of the Stefan problems: latent heat @p L [J/kg],
      /// walls at @p T_w [K], melt initially at @p T0 [K].
      HeatSettings
      stefan_settings(double L, double T_w, double T0, double k_s, double k_l);

      /// Solid thickness sum V f_s / width [m] of a 2D strip @p n_y
      /// particles wide.
      double
      solid_thickness(const Strip<2> &strip, unsigned int n_y);

      /**
       * One-phase Stefan problem at Stefan number @p St, @p n particles
       * across l = 0.1 m: relative front errors at s = l/4 and s = l/2 [-]
       * (signed); fills @p cost when given.
       */
      std::pair<double, double>
      stefan_error(
        double             St,
        unsigned int       n,
        SceneCost         *cost        = nullptr,
        ThermalIntegration integration = ThermalIntegration::explicit_euler,
        double             implicit_tolerance = 7.5e-4);

      /// Heat settings of the A356 hard cases: library A356 melt at 680 °C
      /// (953.15 K), solidification by @p model, particles frozen at
      /// coherency.
      HeatSettings
      a356_settings(SolidFractionModel model);

      /// Figures of the copper chill against A356 (hard case).
      struct ChillFigures
      {
        /// Lowest and highest melt or chill temperature over the run [K].
        double T_lo = 0., T_hi = 0.;
        /// Relative energy ledger imbalance at the end [-].
        double ledger = 0.;
        /// Largest solid fraction next to the chill face [-].
        double f_near = 0.;
        /// Mean solid fraction at the end [-].
        double mean_solid_fraction = 0.;
        /// Every particle finite with f_s in [0, 1] at the end.
        bool sane = true;
        /// Steps taken.
        unsigned int n_steps = 0;
      };

      /**
       * A356 at 680 °C against a copper chill (390 W/(m K)) at 25 °C, two
       * conducting SPH materials in one strip 40 particles across 0.04 m,
       * insulated outside, for @p t_end [s]: a conductivity and effusivity
       * contrast with freezing at the chill face in the first steps.
       */
      ChillFigures
      copper_chill_against_a356(
        double             t_end       = 3.,
        ThermalIntegration integration = ThermalIntegration::explicit_euler);

      /// Figures of the narrow freezing range (hard case).
      struct FreezingRangeFigures
      {
        /// Largest rise of any particle's temperature above its running
        /// minimum [K] (the exact solution falls monotonically).
        double overshoot = 0.;
        /// Mean solid fraction at the end [-].
        double mean_solid_fraction = 0.;
        /// Every particle finite with f_s in [0, 1] at every step.
        bool sane = true;
        /// Steps taken.
        unsigned int n_steps = 0;
      };

      /**
       * An alloy with a 1 K freezing range (600-601 °C, A356-like
       * properties) cooled from one side by a 300 °C wall, 40 particles
       * across 0.05 m, for @p t_end [s], with @p model.
       */
      FreezingRangeFigures
      narrow_freezing_range(SolidFractionModel model, double t_end = 20.);
    } // namespace reference
  }   // namespace sph
} // namespace sphcast

#endif
