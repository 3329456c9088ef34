/**
 * @file
 * The fluid-wall pair term of Monaghan's (1994) repulsive walls in the
 * momentum equation. Internal to the library.
 */
#ifndef sphcast_sph_wall_monaghan1994_h
#define sphcast_sph_wall_monaghan1994_h

#include "flow_pair_terms.h"

#include <sphcast/sph/repulsion_monaghan1994.h>

namespace sphcast
{
  namespace sph
  {
    namespace internal
    {
      /**
       * Momentum of a fluid particle i from a particle j of a repulsive
       * wall (BoundaryModel::monaghan1994): Monaghan's repulsion with
       * r0 = dp and D = 0.1 c0^2, strong enough to stop a particle at the
       * sound speed's tenth (the flow's scale), soft enough that its
       * stiffness 8 D/r0^2 stays inside the acoustic step; plus the no-slip
       * viscosity against j's own velocity at i's density. The wall carries
       * no pressure.
       */
      template <int dim>
      struct WallMonaghan1994Momentum
      {
        RepulsionMonaghan1994<dim> repulsion;
        /// Velocity of every particle [m/s].
        const Vec<dim>          *velocity;
        NoSlipWallViscosity<dim> viscosity;

        /**
         * Add j's contribution to @p a [m/s^2]; the repulsion holds no
         * energy in the diagnostics.
         * @param r x_i - x_j [m], of length @p rn, |r|^2 = @p r2
         * @param F kernel gradient factor [1/m^(d+2)]
         */
        SPHCAST_ALWAYS_INLINE void
        add(const FluidParticleTerms<dim> &i,
            const std::size_t              j,
            const Vec<dim>                &r,
            const double                   rn,
            const double                   r2,
            const double                   F,
            Vec<dim>                      &a,
            double &) const
        {
          if (rn < repulsion.range())
            a += repulsion.acceleration(r, r2);
          if (viscosity.active(i.viscosity))
            {
              const Vec<dim> v_ij = i.velocity - velocity[j];
              viscosity.add_to(a,
                               v_ij,
                               r,
                               r2,
                               i.wall_pair_mass,
                               i.density,
                               i.density,
                               i.viscosity,
                               F);
            }
        }
      };
    } // namespace internal
  }   // namespace sph
} // namespace sphcast

#endif
