#ifndef sphcast_sph_kernel_correction_bonet1999_h
#define sphcast_sph_kernel_correction_bonet1999_h

#include <Eigen/Dense>
#include <cmath>
#include <cstddef>
#include <sphcast/sph/neighbour_search.h>
#include <sphcast/sph/vec.h>
#include <vector>

namespace sphcast
{
  namespace sph
  {
    /**
     * Corrected kernel gradient of Bonet & Lok (1999), "Variational and
     * momentum preservation aspects of SPH formulations", CMAME 180:
     * `grad f_i = L_i sum_j V_j (f_j - f_i) grad_i W_ij` with
     * `L_i = (sum_j V_j grad_i W_ij ⊗ (x_j - x_i))^-1`.
     *
     * The difference form (seed eq. 12) alone is exact for a linear field
     * only where the kernel sum is complete and symmetric; at a free surface,
     * a wall or on a disordered lattice its first moment is not the identity
     * and the gradient is off by tens of per cent. Multiplying by the
     * inverse of that moment restores first-order consistency: the gradient
     * of any linear field is exact to round-off, whatever the particle
     * arrangement and volumes, as long as the neighbours span the space.
     * That is what a temperature gradient wants (Niyama criterion at the
     * melt's surface and walls); the momentum equation keeps the symmetric,
     * conservative form (seed eq. 13).
     *
     * Use: one accumulator per particle, add() every neighbour, then
     * gradient(). Eigen fixed-size 2x2 / 3x3 matrices with closed-form
     * inverses, so this is a few dozen flops per particle beyond the sum.
     * Eigen's fixed-size types here are used only inside sph/ translation
     * units (all built with the same instruction set), never stored in
     * arrays that cross into deal.II code.
     */
    template <int dim>
    class KernelCorrectionBonet1999
    {
    public:
      using Matrix = Eigen::Matrix<double, dim, dim>;
      using Vector = Eigen::Matrix<double, dim, 1>;

      /**
       * Relative determinant below which the moment is taken as singular
       * (fewer than dim independent neighbour directions) and gradient()
       * falls back to the uncorrected sum [-]. The moment of a full support
       * is the identity, so this compares with 1.
       */
      static constexpr double singular_determinant = 1e-6;

      /**
       * Add neighbour j of particle i.
       * @param r_ij `x_i - x_j` [m]
       * @param F    gradient factor, `grad_i W_ij = r_ij F` [1/m^(dim+2)]
       * @param V_j  volume m_j/rho_j [m^dim]
       * @param df   `f_j - f_i` [unit of f]
       */
      void
      add(const Vec<dim> &r_ij,
          const double    F,
          const double    V_j,
          const double    df)
      {
        // grad W ⊗ (x_j - x_i) = (r F) ⊗ (-r).
        const double s = -V_j * F;
        for (int a = 0; a < dim; ++a)
          {
            for (int b = 0; b < dim; ++b)
              moment_(a, b) += s * r_ij[a] * r_ij[b];
            sum_(a) += V_j * F * df * r_ij[a];
          }
      }

      /// The first moment `sum_j V_j grad_i W_ij ⊗ (x_j - x_i)` [-].
      const Matrix &
      moment() const
      {
        return moment_;
      }

      /// Whether the moment can be inverted (see singular_determinant).
      bool
      invertible() const
      {
        return std::abs(moment_.determinant()) > singular_determinant;
      }

      /// The uncorrected difference gradient `sum_j V_j (f_j - f_i) grad W`
      /// [unit of f / m].
      Vec<dim>
      uncorrected_gradient() const
      {
        Vec<dim> g;
        for (int a = 0; a < dim; ++a)
          g[a] = sum_(a);
        return g;
      }

      /**
       * The corrected gradient `L_i sum_j V_j (f_j - f_i) grad W` [unit of
       * f / m]; the uncorrected one where the moment is singular.
       */
      Vec<dim>
      gradient() const
      {
        if (!invertible())
          return uncorrected_gradient();
        const Vector g = moment_.inverse() * sum_;
        Vec<dim>     r;
        for (int a = 0; a < dim; ++a)
          r[a] = g(a);
        return r;
      }

    private:
      Matrix moment_ = Matrix::Zero();
      Vector sum_    = Vector::Zero();
    };

    /**
     * Corrected gradient of a particle field over a cell list.
     *
     * For every i with `take_part(i)`, sums over the neighbours j with
     * `take_part(j)` within the kernel's support; others get a zero
     * gradient. Threads over i; each result depends only on the fixed
     * neighbour order, so it is bitwise reproducible.
     *
     * @param cells    built on @p x with a cell size >= the kernel support
     * @param x        positions [m]
     * @param volume   particle volumes m/rho [m^dim]
     * @param f        the field [any unit]
     * @param W        kernel (gradient_factor(), support_radius())
     * @param take_part predicate on a particle index
     * @param gradient output, resized to x.size() [unit of f / m]
     * @param n_threads OpenMP threads
     * @return number of particles whose moment was singular (uncorrected)
     */
    template <int dim, class Kernel, class Predicate>
    std::size_t
    corrected_gradient_bonet1999(const CellList<dim>         &cells,
                                 const std::vector<Vec<dim>> &x,
                                 const std::vector<double>   &volume,
                                 const std::vector<double>   &f,
                                 const Kernel                &W,
                                 const Predicate             &take_part,
                                 std::vector<Vec<dim>>       &gradient,
                                 const unsigned int           n_threads = 1)
    {
      const std::size_t n = x.size();
      gradient.assign(n, Vec<dim>());
      const double support  = W.support_radius();
      std::size_t  singular = 0;
#pragma omp parallel for num_threads(n_threads) reduction(+ : singular) schedule(static)
      for (std::size_t i = 0; i < n; ++i)
        {
          if (!take_part(i))
            continue;
          KernelCorrectionBonet1999<dim> c;
          const double                   f_i = f[i];
          cells.for_each_neighbour(
            i,
            x,
            support,
            [&](const std::size_t j, const Vec<dim> &r, const double rn) {
              if (take_part(j))
                c.add(r, W.gradient_factor(rn), volume[j], f[j] - f_i);
            });
          singular += !c.invertible();
          gradient[i] = c.gradient();
        }
      return singular;
    }
  } // namespace sph
} // namespace sphcast

#endif
