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
        const double s = m_j * mu_sum / (rho_i * rho_j) * r2 * F / (r2 + eta2_);
        return s * v_ij;
      }

    private:
      double eta2_;
    };
  } // namespace sph
} // namespace sphcast

#endif
