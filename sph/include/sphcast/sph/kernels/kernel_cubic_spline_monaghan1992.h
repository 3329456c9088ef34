#ifndef sphcast_sph_kernel_cubic_spline_monaghan1992_h
#define sphcast_sph_kernel_cubic_spline_monaghan1992_h

#include <cmath>

namespace sphcast
{
  namespace sph
  {
    /**
     * The cubic B-spline kernel (Monaghan & Lattanzio 1985, Monaghan 1992),
     * seed eq. (7) with the normalisation the seed omits:
     * `W = sigma_d / h^d * w(q)`, `q = r/h`,
     * `w = 2/3 - q^2 + q^3/2` on [0,1), `(2-q)^3/6` on [1,2), 0 beyond, with
     * `sigma_1 = 1`, `sigma_2 = 15/(7 pi)`, `sigma_3 = 3/(2 pi)`.
     * Support radius 2h.
     *
     * All members are inline and branch-light: value() and gradient_factor()
     * are called once per pair per term, the hottest code in sphcast.
     */
    template <int dim>
    class CubicSplineKernel
    {
    public:
      /// Kernel with smoothing length @p h [m].
      explicit CubicSplineKernel(const double h)
        : h_(h)
        , inv_h_(1. / h)
        , norm_(sigma() * std::pow(inv_h_, dim))
        , grad_norm_(sigma() * std::pow(inv_h_, dim + 2))
      {}

      /// Smoothing length h [m].
      double
      h() const
      {
        return h_;
      }

      /// Support radius 2h [m]: the kernel vanishes beyond it.
      double
      support_radius() const
      {
        return 2. * h_;
      }

      /// W(r) [1/m^dim].
      double
      value(const double r) const
      {
        const double q = r * inv_h_;
        if (q < 1.)
          return norm_ * (2. / 3. - q * q + 0.5 * q * q * q);
        if (q < 2.)
          {
            const double s = 2. - q;
            return norm_ * s * s * s * (1. / 6.);
          }
        return 0.;
      }

      /**
       * F(r) with `grad_i W_ij = r_ij F(|r_ij|)` [1/m^(dim+2)]: the radial
       * derivative divided by r, finite at r = 0, so that callers never divide
       * by a vanishing distance. Negative inside the support.
       */
      double
      gradient_factor(const double r) const
      {
        const double q = r * inv_h_;
        // dw/dq / q
        if (q < 1.)
          return grad_norm_ * (-2. + 1.5 * q);
        if (q < 2.)
          {
            const double s = 2. - q;
            return grad_norm_ * (-0.5 * s * s / q);
          }
        return 0.;
      }

      /// Normalisation sigma_d of the dimensionless kernel [-].
      static constexpr double
      sigma()
      {
        return dim == 1 ? 1. :
               dim == 2 ? 15. / (7. * 3.14159265358979323846) :
                          3. / (2. * 3.14159265358979323846);
      }

    private:
      double h_;
      double inv_h_;
      double norm_;
      double grad_norm_;
    };
  } // namespace sph
} // namespace sphcast

#endif
