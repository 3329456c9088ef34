/**
 * @file
 * Adami, Hu & Adams' (2012) dummy-particle walls as a wall model (see
 * Simulation::Implementation::for_wall_model()): the boundary particles'
 * pressure, density and no-slip velocity extrapolated from their fluid
 * neighbours, the walls' share of the continuity equation, and the fluid-wall
 * pair term of the momentum equation with its two optional additions, the Zhang
 * (2017) impact pressure and the Monaghan (1994) contact backstop. Internal to
 * the library.
 */
#ifndef sphcast_sph_wall_adami2012_h
#define sphcast_sph_wall_adami2012_h

#include "flow_pair_terms.h"

#include <algorithm>
#include <sphcast/sph/flow/equation_of_state_tait.h>
#include <sphcast/sph/particles.h>
#include <sphcast/sph/walls/repulsion_monaghan1994.h>
#include <sphcast/sph/walls/wall_impact_pressure_zhang2017.h>

namespace sphcast
{
  namespace sph
  {
    namespace internal
    {
      /**
       * The dummy walls of Adami, Hu & Adams (2012). Each boundary particle
       * carries the pressure and velocity of a Shepard average over its
       * fluid neighbours (eqs. 22, 27, 28); the fluid sees it through the
       * continuity equation, with the mass rho0 V0 of
       * FluidParticleTerms::wall_pair_mass, and the symmetric pressure
       * term, plus the impact pressure (WallImpactPressure::zhang2017), the
       * contact backstop (WallContactForce::monaghan1994, wall particles
       * only) and the no-slip viscosity against the extrapolated velocity.
       */
      template <int dim>
      struct WallAdami2012
      {
        /// The boundary particles take their state from the fluid's
        /// average (extrapolate()).
        static constexpr bool extrapolates = true;
        /// The walls enter the continuity equation (continuity()).
        static constexpr bool in_continuity = true;

        /// Pressure of every particle [Pa]; written for boundary particles.
        double *pressure;
        /// Density of every particle [kg/m^3]; written for boundary
        /// particles.
        double *density;
        /// Velocity of every particle [m/s].
        const Vec<dim> *velocity;
        /// Velocity a boundary particle shows to the viscous term [m/s];
        /// written by extrapolate().
        Vec<dim> *wall_viscous_velocity;
        /// Kind of every particle.
        const ParticleKind *kind;
        /// P_j/rho_j^2 of every particle [m^5/(kg s^2)]: valid in the
        /// momentum pass only (add()).
        const double *pressure_term;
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
         * State of boundary particle @p w from the kernel-weighted sums over
         * its fluid neighbours f (sum_w > 0): pressure
         * max(0, (sum_f P_f W + (g - a_w) . sum_f rho_f r_wf W) / sum_f W)
         * (eq. 27), the density of that pressure (kept above rho0/2, as
         * tension below -B has none) and the no-slip velocity
         * 2 v_w - sum_f v_f W / sum_f W (eqs. 22, 23).
         * @param e     the boundary particle's equation of state
         * @param ga    g - a_w, gravity less the wall's acceleration
         *              [m/s^2]
         */
        void
        extrapolate(const std::size_t          w,
                    const TaitEquationOfState &e,
                    const Vec<dim>            &ga,
                    const double               sum_w,
                    const double               sum_p,
                    const Vec<dim>            &sum_rho_r,
                    const Vec<dim>            &sum_v) const
        {
          const double pw = std::max(0., (sum_p + dot(ga, sum_rho_r)) / sum_w);
          pressure[w]     = pw;
          density[w] = std::max(e.density(pw), 0.5 * e.reference_density());
          wall_viscous_velocity[w] = 2. * velocity[w] - (1. / sum_w) * sum_v;
        }

        /**
         * Boundary particle j's term in the continuity equation of fluid
         * particle i, before the factor rho0 V0 [kg]: (v_i - v_j) . r F
         * [1/(m^d s)].
         * @param r x_i - x_j [m]
         * @param F kernel gradient factor [1/m^(d+2)]
         */
        SPHCAST_ALWAYS_INLINE double
        continuity(const Vec<dim>   &v_i,
                   const std::size_t j,
                   const Vec<dim>   &r,
                   const double      F) const
        {
          return dot(v_i - velocity[j], r) * F;
        }

        /**
         * Add boundary particle j's contribution to the acceleration @p a
         * of fluid particle i [m/s^2] and the contact potential to
         * @p contact_energy [J].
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
