/**
 * @file
 * What the fluid-boundary pair terms of the momentum equation share: the
 * values of the fluid particle that the pair loop holds once per particle,
 * and the no-slip wall viscosity that both wall models apply. Internal to
 * the library (see simulation_implementation.h).
 */
#ifndef sphcast_sph_flow_pair_terms_h
#define sphcast_sph_flow_pair_terms_h

#include <cstddef>
#include <sphcast/sph/flow/viscosity_cleary1998.h>
#include <sphcast/sph/flow/viscosity_morris1997.h>
#include <sphcast/sph/scene_settings.h>
#include <sphcast/sph/vec.h>

// The pair lambdas are the hot loop; GCC otherwise keeps the larger ones
// out of line (a call per pair).
#if !defined(SPHCAST_ALWAYS_INLINE) && defined(__GNUC__)
#  define SPHCAST_ALWAYS_INLINE __attribute__((always_inline))
#elif !defined(SPHCAST_ALWAYS_INLINE)
#  define SPHCAST_ALWAYS_INLINE
#endif

namespace sphcast
{
  namespace sph
  {
    namespace internal
    {
      /**
       * The fluid particle i of a fluid-boundary pair, as the momentum loop
       * holds it while it visits i's boundary neighbours.
       */
      template <int dim>
      struct FluidParticleTerms
      {
        /// Density rho_i [kg/m^3].
        double density;
        /// 1/rho_i [m^3/kg].
        double inverse_density;
        /// P_i/rho_i^2 [m^5/(kg s^2)].
        double pressure_term;
        /// Mass m_i [kg].
        double mass;
        /**
         * Mass a boundary neighbour weighs in the pair, rho0 V0 of i's
         * material [kg]: a wall particle at the fluid's pressure then has
         * the fluid's volume m/rho, and sum_j V_j grad W stays zero across
         * the wall. (A fixed wall volume, mass rho_w V0, pushes the fluid
         * off the wall with a force ~ P^2/(rho c^2); measured: 0.6 m/s^2 at
         * 10 cm of water.)
         */
        double wall_pair_mass;
        /// Dynamic viscosity mu_i [Pa s].
        double viscosity;
        /// Velocity v_i [m/s].
        Vec<dim> velocity;
      };

      /**
       * The viscous force of a no-slip wall on a fluid particle: the
       * scene's viscosity model between the fluid particle and the wall
       * particle, with 2 mu_i for mu_i + mu_j (the wall carries the
       * fluid's viscosity).
       */
      template <int dim>
      class NoSlipWallViscosity
      {
      public:
        /**
         * @param no_slip whether the walls are no-slip (SlipCondition)
         * @param model   the scene's viscosity model
         */
        NoSlipWallViscosity(const bool                      no_slip,
                            const ViscosityModel            model,
                            const ViscosityCleary1998<dim> &cleary,
                            const ViscosityMorris1997<dim> &morris)
          : no_slip_(no_slip)
          , model_(model)
          , cleary_(cleary)
          , morris_(morris)
        {}

        /// Whether the wall acts on a fluid particle of viscosity @p mu_i
        /// [Pa s].
        bool
        active(const double mu_i) const
        {
          return no_slip_ && mu_i > 0.;
        }

        /**
         * Add the wall particle's viscous acceleration to @p a [m/s^2].
         * @param v_ij  v_i minus the velocity the wall shows [m/s]
         * @param r     x_i - x_j [m], |r|^2 = @p r2 [m^2]
         * @param m_j   the wall particle's pair mass [kg]
         * @param rho_j the wall particle's density [kg/m^3]
         * @param mu_i  the fluid particle's viscosity [Pa s]
         * @param F     kernel gradient factor [1/m^(d+2)]
         */
        void
        add_to(Vec<dim>       &a,
               const Vec<dim> &v_ij,
               const Vec<dim> &r,
               const double    r2,
               const double    m_j,
               const double    rho_i,
               const double    rho_j,
               const double    mu_i,
               const double    F) const
        {
          if (model_ == ViscosityModel::cleary1998)
            a += cleary_.acceleration(
              v_ij, r, r2, m_j, rho_i, rho_j, 2. * mu_i, F);
          else if (model_ == ViscosityModel::morris1997)
            a +=
              morris_.acceleration(v_ij, r2, m_j, rho_i, rho_j, 2. * mu_i, F);
        }

      private:
        bool                     no_slip_;
        ViscosityModel           model_;
        ViscosityCleary1998<dim> cleary_;
        ViscosityMorris1997<dim> morris_;
      };
    } // namespace internal
  }   // namespace sph
} // namespace sphcast

#endif
