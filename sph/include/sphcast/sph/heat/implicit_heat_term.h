#ifndef sphcast_sph_implicit_heat_term_h
#define sphcast_sph_implicit_heat_term_h

#include <sphcast/sph/physics_module.h>
#include <vector>

namespace sphcast
{
  namespace sph
  {
    /**
     * A heat term outside the conduction sum (a module that adds to
     * Particles::enthalpy_rate in its compute_rates(), such as the
     * melt–mould exchange) as the implicit heat step needs it: evaluated at
     * each Newton iterate, with its derivative. Registered with
     * HeatPhysicsModule::add_implicit_term().
     */
    template <int dim>
    class ImplicitHeatTerm
    {
    public:
      virtual ~ImplicitHeatTerm() = default;

      /**
       * At the particles' current temperatures (the Newton iterate): add
       * this term's heat into `ctx.particles.enthalpy_rate` [W/kg], as
       * compute_rates() does, and its `-dQ_i/dT_i` [W/K] (W/(m K) in 2D)
       * into @p diagonal, indexed like the particles.
       */
      virtual void
      add_implicit_heat(StepContext<dim>    &ctx,
                        std::vector<double> &diagonal) = 0;
    };
  } // namespace sph
} // namespace sphcast

#endif
