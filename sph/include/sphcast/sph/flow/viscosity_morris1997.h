#ifndef sphcast_sph_viscosity_morris1997_h
#define sphcast_sph_viscosity_morris1997_h

#include <sphcast/sph/vec.h>

namespace sphcast
{
  namespace sph
  {
    /**
     * Morris, Fox & Zhu's (1997) laminar viscosity:
     * `a_i += sum_j m_j (mu_i + mu_j)/(rho_i rho_j)
     *         (r_ij·grad_i W_ij)/(r_ij^2 + eta^2) v_ij`.
     * Consistent for lap(v) without a tuned factor, but acts along v_ij, so
     * it does not conserve angular momentum.
     */
    template <int dim>
    class ViscosityMorris1997
    {
    public:
      /// @param eta2 regulariser eta^2 = (0.1 h)^2 [m^2].
      explicit ViscosityMorris1997(const double eta2)
        : eta2_(eta2)
      {}

      /**
       * Contribution of j to the acceleration of i [m/s^2].
       * @param mu_sum mu_i + mu_j [Pa s]
       * @param F      gradient factor [1/m^(d+2)]
       */
      Vec<dim>
      acceleration(const Vec<dim> &v_ij,
                   const double    r2,
                   const double    m_j,
                   const double    rho_i,
                   const double    rho_j,
                   const double    mu_sum,
                   const double    F) const
      {
        return (m_j * pair_factor(r2, 1. / (rho_i * rho_j), mu_sum, F)) * v_ij;
      }

      /**
       * The pair's factor s [1/(kg s)]: i gains `m_j s v_ij`, j gains
       * `-m_i s v_ij`, for a symmetric pair loop.
       * @param inv_rho_ij 1/(rho_i rho_j) [m^6/kg^2]
       */
      double
      pair_factor(const double r2,
                  const double inv_rho_ij,
                  const double mu_sum,
                  const double F) const
      {
        return mu_sum * inv_rho_ij * r2 * F / (r2 + eta2_);
      }

    private:
      double eta2_;
    };
  } // namespace sph
} // namespace sphcast

#endif
