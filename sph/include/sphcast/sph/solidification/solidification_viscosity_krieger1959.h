#ifndef sphcast_sph_solidification_viscosity_krieger1959_h
#define sphcast_sph_solidification_viscosity_krieger1959_h

#include <algorithm>
#include <cmath>
#include <sphcast/sph/heat/heat_settings.h>

namespace sphcast
{
  namespace sph
  {
    /**
     * Viscosity of a suspension of solid grains in the melt, Krieger &
     * Dougherty (1959), Trans. Soc. Rheol. 3:137:
     * `mu = mu_l (1 - f_s/f_max)^(-[eta] f_max)` [Pa s],
     * with the liquid viscosity @p mu_liquid [Pa s], solid fraction @p f_s
     * [-], maximum packing @p f_max [-] and intrinsic viscosity
     * @p intrinsic_viscosity [eta] [-] (2.5 for spheres, which gives
     * Einstein's `mu_l (1 + 2.5 f_s)` for dilute suspensions). It diverges
     * at f_max, so the ratio is capped at @p max_ratio: the SPH time step
     * `0.125 h^2/nu` must stay finite, and a particle that stiff is frozen
     * at the coherency fraction anyway.
     */
    inline double
    mushy_viscosity_krieger1959(const double mu_liquid,
                                const double f_s,
                                const double f_max,
                                const double intrinsic_viscosity,
                                const double max_ratio)
    {
      const double phi = std::clamp(f_s, 0., 1.) / f_max;
      if (phi >= 1.)
        return mu_liquid * max_ratio;
      const double ratio = std::pow(1. - phi, -intrinsic_viscosity * f_max);
      return mu_liquid * std::min(ratio, max_ratio);
    }

    /**
     * Viscosity of the mushy melt [Pa s] by the model chosen in
     * @p settings, from the liquid viscosity @p mu_liquid [Pa s] and the
     * solid fraction @p f_s [-]: what the flow solver's viscous term uses
     * for a fluid particle.
     */
    inline double
    mushy_viscosity(const SolidificationSettings &settings,
                    const double                  mu_liquid,
                    const double                  f_s)
    {
      if (!settings.enabled ||
          settings.viscosity_model == MushyViscosityModel::none)
        return mu_liquid;
      return mushy_viscosity_krieger1959(mu_liquid,
                                         f_s,
                                         settings.maximum_packing_fraction,
                                         settings.intrinsic_viscosity,
                                         settings.maximum_viscosity_ratio);
    }
  } // namespace sph
} // namespace sphcast

#endif
