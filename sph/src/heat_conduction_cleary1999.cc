#include <array>
#include <cmath>
#include <limits>
#include <sphcast/sph/heat_conduction_cleary1999.h>
#include <sphcast/sph/kernel_cubic_spline_monaghan1992.h>
#include <sphcast/sph/kernel_wendland1995.h>
#include <stdexcept>

namespace sphcast
{
  namespace sph
  {
    namespace
    {
      /// Solve the symmetric positive definite `M g = b` in place of b; falls
      /// back to `b / (tr M / dim)` when M is near singular (a particle with
      /// neighbours on a line only).
      template <int dim>
      Vec<dim>
      solve_symmetric(const std::array<std::array<double, dim>, dim> &M,
                      const Vec<dim>                                 &b)
      {
        double trace = 0;
        for (int d = 0; d < dim; ++d)
          trace += M[d][d];
        Vec<dim> g;
        if (!(trace > 0.))
          return g;
        const double scale = trace / dim;
        if constexpr (dim == 1)
          {
            g[0] = b[0] / M[0][0];
            return g;
          }
        else if constexpr (dim == 2)
          {
            const double det = M[0][0] * M[1][1] - M[0][1] * M[1][0];
            if (det > 1e-6 * scale * scale)
              {
                g[0] = (M[1][1] * b[0] - M[0][1] * b[1]) / det;
                g[1] = (M[0][0] * b[1] - M[1][0] * b[0]) / det;
                return g;
              }
          }
        else
          {
            const double c00 = M[1][1] * M[2][2] - M[1][2] * M[2][1];
            const double c01 = M[1][2] * M[2][0] - M[1][0] * M[2][2];
            const double c02 = M[1][0] * M[2][1] - M[1][1] * M[2][0];
            const double det = M[0][0] * c00 + M[0][1] * c01 + M[0][2] * c02;
            if (det > 1e-6 * scale * scale * scale)
              {
                const double c10 = M[0][2] * M[2][1] - M[0][1] * M[2][2];
                const double c11 = M[0][0] * M[2][2] - M[0][2] * M[2][0];
                const double c12 = M[0][1] * M[2][0] - M[0][0] * M[2][1];
                const double c20 = M[0][1] * M[1][2] - M[0][2] * M[1][1];
                const double c21 = M[0][2] * M[1][0] - M[0][0] * M[1][2];
                const double c22 = M[0][0] * M[1][1] - M[0][1] * M[1][0];
                g[0]             = (c00 * b[0] + c10 * b[1] + c20 * b[2]) / det;
                g[1]             = (c01 * b[0] + c11 * b[1] + c21 * b[2]) / det;
                g[2]             = (c02 * b[0] + c12 * b[1] + c22 * b[2]) / det;
                return g;
              }
          }
        return (1. / scale) * b;
      }

      /// A heat-transfer-coefficient wall neighbour, kept until the wall
      /// normal at i is known.
      template <int dim>
      struct WallPair
      {
        std::size_t j;
        Vec<dim>    r_ij;
        double      r;
        double      F;
      };
    } // namespace



    template <int dim>
    HeatConductionCleary1999<dim>::HeatConductionCleary1999(
      const double        h,
      const ThermalKernel kernel)
      : h(h)
      , kernel(kernel)
    {
      if (!(h > 0.))
        throw std::invalid_argument(
          "heat conduction: smoothing length must be positive");
    }



    template <int dim>
    void
    HeatConductionCleary1999<dim>::compute(
      const Particles<dim>            &particles,
      const CellList<dim>             &cells,
      const std::vector<ThermalRole>  &role,
      const std::vector<double>       &conductivity,
      const std::vector<double>       &kirchhoff,
      const std::vector<double>       &wall_htc,
      const std::vector<std::uint8_t> &want_gradient,
      std::vector<double>             &heat_rate,
      std::vector<double>             &wall_heat_rate,
      std::vector<Vec<dim>>           &gradient) const
    {
      if (kernel == ThermalKernel::cubic_spline_monaghan1992)
        compute_with(CubicSplineKernel<dim>(h),
                     particles,
                     cells,
                     role,
                     conductivity,
                     kirchhoff,
                     wall_htc,
                     want_gradient,
                     heat_rate,
                     wall_heat_rate,
                     gradient);
      else
        compute_with(WendlandC2Kernel<dim>(h),
                     particles,
                     cells,
                     role,
                     conductivity,
                     kirchhoff,
                     wall_htc,
                     want_gradient,
                     heat_rate,
                     wall_heat_rate,
                     gradient);
    }



    template <int dim>
    template <class Kernel>
    void
    HeatConductionCleary1999<dim>::compute_with(
      const Kernel                    &w,
      const Particles<dim>            &particles,
      const CellList<dim>             &cells,
      const std::vector<ThermalRole>  &role,
      const std::vector<double>       &conductivity,
      const std::vector<double>       &kirchhoff,
      const std::vector<double>       &wall_htc,
      const std::vector<std::uint8_t> &want_gradient,
      std::vector<double>             &heat_rate,
      std::vector<double>             &wall_heat_rate,
      std::vector<Vec<dim>>           &gradient) const
    {
      const std::size_t n = particles.n_particles();
      heat_rate.assign(n, 0.);
      wall_heat_rate.assign(n, 0.);
      const bool any_gradient = !want_gradient.empty();
      if (any_gradient)
        gradient.resize(n);

      const double     radius = w.support_radius();
      const double     eta2   = 0.01 * h * h;
      const auto      &x      = particles.position;
      const auto      &T      = particles.temperature;
      constexpr double inf    = std::numeric_limits<double>::infinity();

#pragma omp parallel
      {
        std::vector<WallPair<dim>> htc_pairs;
#pragma omp for schedule(static)
        for (std::size_t i = 0; i < n; ++i)
          {
            if (role[i] != ThermalRole::active)
              continue;
            const double V_i    = particles.mass[i] / particles.density[i];
            const double k_i    = conductivity[i];
            const double T_i    = T[i];
            const auto   mat_i  = particles.material[i];
            const bool   grad   = any_gradient && want_gradient[i];
            double       q      = 0.;
            double       q_wall = 0.;
            Vec<dim>     normal;
            Vec<dim>     b;
            std::array<std::array<double, dim>, dim> M{};
            htc_pairs.clear();

            cells.for_each_neighbour(
              i,
              x,
              radius,
              [&](const std::size_t j, const Vec<dim> &r_ij, const double r) {
                const ThermalRole role_j = role[j];
                if (role_j == ThermalRole::adiabatic)
                  return;
                const double F   = w.gradient_factor(r);
                const double V_j = particles.mass[j] / particles.density[j];
                if (grad)
                  {
                    // grad_i W_ij = r_ij F; x_j - x_i = -r_ij.
                    const double c = V_j * F;
                    for (int a = 0; a < dim; ++a)
                      {
                        b[a] += c * (T[j] - T_i) * r_ij[a];
                        for (int e = 0; e < dim; ++e)
                          M[a][e] -= c * r_ij[a] * r_ij[e];
                      }
                  }
                switch (role_j)
                  {
                    case ThermalRole::active:
                      if (particles.material[j] == mat_i)
                        q += pair_heat_rate_kirchhoff(
                          V_i, V_j, kirchhoff[i], kirchhoff[j], r, F, eta2);
                      else
                        q += pair_heat_rate(
                          V_i,
                          V_j,
                          pair_conductance_cleary1999(k_i, conductivity[j]),
                          T_i,
                          T[j],
                          r,
                          F,
                          eta2);
                      break;
                      case ThermalRole::fixed_wall: {
                        const double Q = pair_heat_rate(
                          V_i,
                          V_j,
                          series_pair_conductance(k_i, inf, inf, 0.),
                          T_i,
                          T[j],
                          r,
                          F,
                          eta2);
                        q += Q;
                        q_wall -= Q;
                        break;
                      }
                    case ThermalRole::htc_wall:
                      normal += (V_j * F) * r_ij;
                      htc_pairs.push_back({j, r_ij, r, F});
                      break;
                    default:
                      break;
                  }
              });

            if (!htc_pairs.empty())
              {
                const double nn = norm(normal);
                if (nn > 0.)
                  normal *= 1. / nn;
                for (const auto &pair : htc_pairs)
                  {
                    const std::size_t j = pair.j;
                    const double V_j = particles.mass[j] / particles.density[j];
                    const double d_n = std::abs(dot(pair.r_ij, normal));
                    const double Q   = pair_heat_rate(
                      V_i,
                      V_j,
                      series_pair_conductance(
                        k_i, inf, wall_htc[particles.material[j]], d_n),
                      T_i,
                      T[j],
                      pair.r,
                      pair.F,
                      eta2);
                    q += Q;
                    q_wall -= Q;
                  }
              }
            heat_rate[i]      = q;
            wall_heat_rate[i] = q_wall;
            if (grad)
              gradient[i] = solve_symmetric<dim>(M, b);
          }
      }
    }



    template class HeatConductionCleary1999<2>;
    template class HeatConductionCleary1999<3>;
  } // namespace sph
} // namespace sphcast
