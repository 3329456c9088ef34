#ifndef sphcast_sph_kernel_wendland1995_h
#define sphcast_sph_kernel_wendland1995_h

#include <cmath>

namespace sphcast
{
  namespace sph
  {
    /**
     * The Wendland (1995) C2 kernel with support radius 2h, `q = r/h`:
     * 1D `W = 5/(8h) (1 - q/2)^3 (1 + 3q/2)`;
     * 2D/3D `W = alpha_d/h^d (1 - q/2)^4 (1 + 2q)`,
     * `alpha_2 = 7/(4 pi)`, `alpha_3 = 21/(16 pi)`.
     *
     * Positive Fourier transform: no pairing instability, hence the better
     * choice than the cubic spline for h/dp above about 1.3.
     */
    template <int dim>
    class WendlandC2Kernel
    {
    public:
      /// Kernel with smoothing length @p h [m].
      explicit WendlandC2Kernel(const double h)
        : h_(h)
        , inv_h_(1. / h)
        , norm_(alpha() * std::pow(inv_h_, dim))
        , grad_norm_(alpha() * std::pow(inv_h_, dim + 2))
      {}

      /// Smoothing length h [m].
      double
      h() const
      {
        return h_;
      }

      /// Support radius 2h [m].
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
        if (q >= 2.)
          return 0.;
        const double s = 1. - 0.5 * q;
        if constexpr (dim == 1)
          return norm_ * s * s * s * (1. + 1.5 * q);
        else
          return norm_ * s * s * s * s * (1. + 2. * q);
      }

      /**
       * F(r) with `grad_i W_ij = r_ij F(|r_ij|)` [1/m^(dim+2)]; finite at
       * r = 0 and negative inside the support.
       */
      double
      gradient_factor(const double r) const
      {
        const double q = r * inv_h_;
        if (q >= 2.)
          return 0.;
        const double s = 1. - 0.5 * q;
        // (dw/dq)/q: 1D -3 q s^2 ... / q ; 2D/3D -5 q s^3 / q
        if constexpr (dim == 1)
          return grad_norm_ * (-3. * s * s);
        else
          return grad_norm_ * (-5. * s * s * s);
      }

      /// Normalisation alpha_d of the dimensionless kernel [-].
      static constexpr double
      alpha()
      {
        return dim == 1 ? 5. / 8. :
               dim == 2 ? 7. / (4. * 3.14159265358979323846) :
                          21. / (16. * 3.14159265358979323846);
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
