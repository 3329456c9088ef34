#ifndef sphcast_sph_wall_impact_pressure_zhang2017_h
#define sphcast_sph_wall_impact_pressure_zhang2017_h

#include <algorithm>
#include <sphcast/sph/vec.h>

namespace sphcast
{
  namespace sph
  {
    /**
     * Zhang, Hu & Adams (2017, JCP 335) acoustic Riemann pressure for a
     * fluid-wall pair of dummy-particle walls (WallImpactPressure::
     * zhang2017). The dummy particle j's normal velocity mirrors the fluid
     * particle i's about the wall's, so u_L - u_R = 2 u_n with u_n i's
     * approach speed along r_j - r_i [m/s]. The interface pressure is
     * p* = p_mean + beta rho_mean u_n, beta = min(3 (u_L - u_R), c0) their
     * low-dissipation limiter, and nothing for separating pairs. It enters
     * the pair's pressure term as 2 (p* - p_mean)/(rho_i rho_j): the
     * water-hammer pressure that stops a splash particle before the
     * continuity equation has compressed it (at 120 m/s along a die face
     * with 20 m/s into it, rho rose 0.5 %, not the 5 % of u_n/c0, and the
     * particle went 0.7 dp past the face; docs/casting_cases.md).
     */
    template <int dim>
    class WallImpactPressureZhang2017
    {
    public:
      /// @param c0 sound speed [m/s], the limiter's cap.
      explicit WallImpactPressureZhang2017(const double c0)
        : c0_(c0)
      {}

      /**
       * Add the impact term to @p c, the pair's P_i/rho_i^2 + P_j/rho_j^2
       * [m^5/(kg s^2)], when i approaches the wall.
       * @param v_i   velocity of the fluid particle [m/s]
       * @param v_j   velocity of the wall particle [m/s]
       * @param r     x_i - x_j [m], of length @p rn > 0
       * @param rho_i density of the fluid particle [kg/m^3]
       * @param inverse_rho_i 1/rho_i [m^3/kg]
       * @param rho_j density of the wall particle [kg/m^3]
       */
      void
      add_to(double         &c,
             const Vec<dim> &v_i,
             const Vec<dim> &v_j,
             const Vec<dim> &r,
             const double    rn,
             const double    rho_i,
             const double    inverse_rho_i,
             const double   &rho_j) const
      {
        const double du = -2. * dot(v_i - v_j, r) / rn;
        if (du > 0.)
          {
            const double beta = std::min(3. * du, c0_);
            c += beta * 0.5 * (rho_i + rho_j) * du * inverse_rho_i / rho_j;
          }
      }

    private:
      double c0_;
    };
  } // namespace sph
} // namespace sphcast

#endif
