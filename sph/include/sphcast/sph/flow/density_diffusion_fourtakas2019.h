#ifndef sphcast_sph_density_diffusion_fourtakas2019_h
#define sphcast_sph_density_diffusion_fourtakas2019_h

#include <cmath>
#include <sphcast/sph/vec.h>

namespace sphcast
{
  namespace sph
  {
    /**
     * delta-SPH density diffusion of Fourtakas, Dominguez, Vacondio & Rogers
     * (2019): the Molteni-Colagrossi term acting on the dynamic density only,
     * `psi_ij = 2 ((rho_j - rho_i) - rho^H_ji) r_ji/(r_ij^2 + eta^2)`,
     * where rho^H_ji is the hydrostatic density difference. We take it as
     * `rho^H_ji = (P^H_j - P^H_i)/c^2(rho_ij) = -rho0 g·r_ij/c^2(rho_ij)`
     * with the Tait sound speed `c^2 = c0^2 (rho/rho0)^(gamma-1)` at the
     * pair's mean density: exact to second order in r_ij, so a resting
     * Tait column sees no diffusion. (With c0 instead, the curvature of the
     * Tait hydrostatic profile leaves a spurious drho/dt ~ delta h c0
     * rho'' that drifts the pressure by ~3 %/s in a 0.1 m water column.)
     * Applied between fluid particles only.
     */
    template <int dim>
    class DensityDiffusionFourtakas2019
    {
    public:
      /**
       * @param delta   coefficient [-]
       * @param h       smoothing length [m]
       * @param c0      sound speed [m/s]
       * @param eta2    regulariser [m^2]
       * @param rho0    reference density [kg/m^3]
       * @param gravity [m/s^2]
       * @param gamma   Tait exponent [-]
       */
      DensityDiffusionFourtakas2019(const double    delta,
                                    const double    h,
                                    const double    c0,
                                    const double    eta2,
                                    const double    rho0,
                                    const Vec<dim> &gravity,
                                    const double    gamma = 7.)
        : coefficient_(2. * delta * h * c0)
        , eta2_(eta2)
        , hydrostatic_(rho0 / (c0 * c0) * gravity)
        , inv_rho0_(1. / rho0)
        , gamma_minus_1_(gamma - 1.)
      {}

      /// Contribution of j to drho_i/dt [kg/(m^3 s)].
      double
      rate(const double    rho_i,
           const double    rho_j,
           const Vec<dim> &r_ij,
           const double    r2,
           const double    V_j,
           const double    F) const
      {
        return flux(rho_i, rho_j, r_ij, r2, F) * V_j;
      }

      /**
       * The pair's flux psi_ij·grad_i W_ij times delta h c0 [kg/(m^5 s)]:
       * i gains `flux V_j`, j gains `-flux V_i` (the mean-density sound
       * speed and the antisymmetric rho^H keep it antisymmetric), so a
       * symmetric pair loop evaluates it once.
       */
      double
      flux(const double    rho_i,
           const double    rho_j,
           const Vec<dim> &r_ij,
           const double    r2,
           const double    F) const
      {
        const double s  = 0.5 * (rho_i + rho_j) * inv_rho0_;
        double       c2 = 1.; // (c/c0)^2
        if (gamma_minus_1_ == 6.)
          {
            const double s2 = s * s;
            c2              = s2 * s2 * s2;
          }
        else
          c2 = std::pow(s, gamma_minus_1_);
        // ((rho_j - rho_i) - rho^H_ji) with rho^H_ji = -rho0 g·r_ij/c^2,
        // over a common denominator: one division per pair, the hot loop's
        // bottleneck.
        return -coefficient_ *
               ((rho_j - rho_i) * c2 + dot(hydrostatic_, r_ij)) * r2 * F /
               (c2 * (r2 + eta2_));
      }

    private:
      double   coefficient_;
      double   eta2_;
      Vec<dim> hydrostatic_;
      double   inv_rho0_;
      double   gamma_minus_1_;
    };
  } // namespace sph
} // namespace sphcast

#endif
