/**
 * @file
 * Monaghan's (1994) repulsive walls as a wall model (see
 * Simulation::Implementation::for_wall_model()): a force on the fluid
 * from one layer of wall particles, which carry no pressure and stay out
 * of the continuity equation. Internal to the library.
 */
#ifndef sphcast_sph_wall_monaghan1994_h
#define sphcast_sph_wall_monaghan1994_h

#include "flow_pair_terms.h"

#include <sphcast/sph/flow/equation_of_state_tait.h>
#include <sphcast/sph/walls/repulsion_monaghan1994.h>

namespace sphcast
{
  namespace sph
  {
    namespace internal
    {
      /**
       * Repulsive walls (BoundaryModel::monaghan1994): Monaghan's
       * repulsion with r0 = dp and D = 0.1 c0^2, strong enough to stop a
       * particle at the sound speed's tenth (the flow's scale), soft enough
       * that its stiffness 8 D/r0^2 stays inside the acoustic step; plus
       * the no-slip viscosity against the wall particle's own velocity at
       * the fluid particle's density. The wall particles rest at rho0 and
       * zero pressure.
       */
      template <int dim>
      struct WallMonaghan1994
      {
        /// The boundary particles keep the resting state.
        static constexpr bool extrapolates = false;
        /// The walls stay out of the continuity equation.
        static constexpr bool in_continuity = false;

        RepulsionMonaghan1994<dim> repulsion;
        /// Velocity of every particle [m/s].
        const Vec<dim>          *velocity;
        NoSlipWallViscosity<dim> viscosity;

        /**
         * Add wall particle j's contribution to the acceleration @p a of
         * fluid particle i [m/s^2]; the repulsion holds no energy in the
         * diagnostics.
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
