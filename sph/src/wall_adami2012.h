/**
 * @file
 * The fluid-wall pair term of Adami, Hu & Adams' (2012) dummy-particle
 * walls in the momentum equation, with its two optional additions: the
 * Zhang (2017) impact pressure and the Monaghan (1994) contact backstop.
 * The boundary particles' extrapolated pressure and velocity, which it
 * reads, come from Simulation::Implementation::boundary_extrapolation()
 * (wall_adami2012.cc). Internal to the library.
 */
#ifndef sphcast_sph_wall_adami2012_h
#define sphcast_sph_wall_adami2012_h

#include "flow_pair_terms.h"

#include <sphcast/sph/particles.h>
#include <sphcast/sph/repulsion_monaghan1994.h>
#include <sphcast/sph/wall_impact_pressure_zhang2017.h>

namespace sphcast
{
  namespace sph
  {
    namespace internal
    {
      /**
       * Momentum of a fluid particle i from a boundary particle j of a
       * dummy wall (Adami 2012, eq. 28 with the pair mass of
       * FluidParticleTerms::wall_pair_mass): the symmetric pressure term
       * with j's extrapolated pressure, plus the impact pressure
       * (WallImpactPressure::zhang2017), the contact backstop
       * (WallContactForce::monaghan1994, wall particles only) and the
       * no-slip viscosity against j's extrapolated velocity.
       */
      template <int dim>
      struct WallAdami2012Momentum
      {
        /// P_j/rho_j^2 of every particle [m^5/(kg s^2)].
        const double *pressure_term;
        /// Density of every particle [kg/m^3].
        const double *density;
        /// Velocity of every particle [m/s].
        const Vec<dim> *velocity;
        /// Velocity a boundary particle shows to the viscous term [m/s].
        const Vec<dim> *wall_viscous_velocity;
        /// Kind of every particle.
        const ParticleKind *kind;
        /// Whether the Zhang (2017) impact pressure is on.
        bool                             impact;
        WallImpactPressureZhang2017<dim> impact_pressure;
        /**
         * Contact backstop: Monaghan's repulsion with r0 = 3/4 dp, or a
         * range of 0 when WallContactForce is off. Walls only: inlet
         * buffers travel with the melt, and frozen melt turns solid beside
         * liquid that may sit closer than r0.
         */
        RepulsionMonaghan1994<dim> contact;
        NoSlipWallViscosity<dim>   viscosity;

        /**
         * Add j's contribution to @p a [m/s^2] and the contact potential
         * to @p contact_energy [J].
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
            double                        &contact_energy) const
        {
          double c_w = i.pressure_term + pressure_term[j];
          if (impact && rn > 0.)
            impact_pressure.add_to(c_w,
                                   i.velocity,
                                   velocity[j],
                                   r,
                                   rn,
                                   i.density,
                                   i.inverse_density,
                                   density[j]);
          a -= (i.wall_pair_mass * c_w * F) * r;
          if (rn < contact.range() && rn > 0. && kind[j] == ParticleKind::wall)
            {
              a += contact.acceleration(r, r2);
              contact_energy += contact.energy(i.mass, r2);
            }
          if (viscosity.active(i.viscosity))
            {
              const Vec<dim> v_ij = i.velocity - wall_viscous_velocity[j];
              viscosity.add_to(a,
                               v_ij,
                               r,
                               r2,
                               i.wall_pair_mass,
                               i.density,
                               density[j],
                               i.viscosity,
                               F);
            }
        }
      };
    } // namespace internal
  }   // namespace sph
} // namespace sphcast

#endif
