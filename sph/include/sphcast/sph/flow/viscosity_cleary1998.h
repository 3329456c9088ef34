#ifndef sphcast_sph_viscosity_cleary1998_h
#define sphcast_sph_viscosity_cleary1998_h

#include <sphcast/sph/vec.h>

namespace sphcast
{
  namespace sph
  {
    /**
     * Cleary's (1998) viscous term, seed eq. (17):
     * `a_i += sum_j m_j xi/(rho_i rho_j) 4 mu_i mu_j/(mu_i + mu_j)
     *         (v_ij·r_ij)/(r_ij^2 + eta^2) grad_i W_ij`.
     * A Taylor expansion gives `xi mu lap(v)/((d+2) rho)` for
     * divergence-free flow, hence the consistent factor xi = d + 2. On a
     * lattice at h = 1.3 dp the discrete sum falls short: Poiseuille
     * start-up gives the effective xi = 4.6 (2D), 5.6 (3D), the defaults of
     * Simulation (docs/verification.md).
     * Momentum-conserving (antisymmetric in i, j) and acts along r_ij only,
     * so it also conserves angular momentum.
     */
    template <int dim>
    class ViscosityCleary1998
    {
    public:
      /// @param xi factor [-]; @param eta2 regulariser eta^2 = (0.1 h)^2 [m^2].
      ViscosityCleary1998(const double xi, const double eta2)
        : xi_(xi)
        , eta2_(eta2)
      {}

      /**
       * Contribution of j to the acceleration of i [m/s^2].
       * @param mu_ij  4 mu_i mu_j/(mu_i + mu_j) [Pa s]
       * @param F      gradient factor, grad_i W_ij = r_ij F [1/m^(d+2)]
       */
      Vec<dim>
      acceleration(const Vec<dim> &v_ij,
                   const Vec<dim> &r_ij,
                   const double    r2,
                   const double    m_j,
                   const double    rho_i,
                   const double    rho_j,
                   const double    mu_ij,
                   const double    F) const
      {
        return (m_j *
                pair_factor(v_ij, r_ij, r2, 1. / (rho_i * rho_j), mu_ij, F)) *
               r_ij;
      }

      /**
       * The pair's factor s [1/(kg s)]: i gains `m_j s r_ij`, j gains
       * `-m_i s r_ij`, for a symmetric pair loop.
       * @param inv_rho_ij 1/(rho_i rho_j) [m^6/kg^2]
       */
      double
      pair_factor(const Vec<dim> &v_ij,
                  const Vec<dim> &r_ij,
                  const double    r2,
                  const double    inv_rho_ij,
                  const double    mu_ij,
                  const double    F) const
      {
        return xi_ * mu_ij * inv_rho_ij * dot(v_ij, r_ij) / (r2 + eta2_) * F;
      }

      /// Factor xi [-].
      double
      xi() const
      {
        return xi_;
      }

    private:
      double xi_;
      double eta2_;
    };
  } // namespace sph
} // namespace sphcast

#endif
