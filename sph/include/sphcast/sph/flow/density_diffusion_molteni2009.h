#ifndef sphcast_sph_density_diffusion_molteni2009_h
#define sphcast_sph_density_diffusion_molteni2009_h

#include <sphcast/sph/vec.h>

namespace sphcast
{
  namespace sph
  {
    /**
     * delta-SPH density diffusion of Molteni & Colagrossi (2009):
     * `drho_i/dt += delta h c0 sum_j psi_ij·grad_i W_ij V_j`,
     * `psi_ij = 2 (rho_j - rho_i) r_ji/(r_ij^2 + eta^2)`.
     * Damps the high-frequency pressure noise of WCSPH. Under gravity it also
     * diffuses the hydrostatic density gradient, which makes a resting column
     * creep slightly; DensityDiffusionFourtakas2019 removes that part.
     * Applied between fluid particles only.
     */
    template <int dim>
    class DensityDiffusionMolteni2009
    {
    public:
      /**
       * @param delta coefficient [-] (0.1 typical)
       * @param h     smoothing length [m]
       * @param c0    sound speed [m/s]
       * @param eta2  regulariser [m^2]
       */
      DensityDiffusionMolteni2009(const double delta,
                                  const double h,
                                  const double c0,
                                  const double eta2)
        : coefficient_(2. * delta * h * c0)
        , eta2_(eta2)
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

      /// The pair's flux [kg/(m^5 s)]: i gains `flux V_j`, j gains
      /// `-flux V_i` (antisymmetric), for a symmetric pair loop.
      double
      flux(const double rho_i,
           const double rho_j,
           const Vec<dim> &,
           const double r2,
           const double F) const
      {
        // r_ji·grad_i W_ij = -r2 F
        return -coefficient_ * (rho_j - rho_i) * r2 * F / (r2 + eta2_);
      }

    private:
      double coefficient_;
      double eta2_;
    };
  } // namespace sph
} // namespace sphcast

#endif
