#ifndef sphcast_sph_solidification_coherency_h
#define sphcast_sph_solidification_coherency_h

#include <cstddef>
#include <sphcast/sph/heat/heat_settings.h>
#include <sphcast/sph/particles.h>

namespace sphcast
{
  namespace sph
  {
    /// What one call of update_coherency() changed.
    struct CoherencyChange
    {
      /// Fluid particles that became frozen.
      std::size_t n_frozen = 0;
      /// Frozen particles that flow again (remelted by hotter melt).
      std::size_t n_remelted = 0;
      /// Kinetic energy of the particles that were stopped [J] (J/m in 2D).
      double kinetic_energy_removed = 0.;
    };

    /**
     * Dendrite coherency: a fluid particle whose solid fraction reached
     * @p settings.coherency_fraction becomes ParticleKind::frozen, its
     * velocity and acceleration are set to zero, and it stays in the thermal
     * problem. Its enthalpy, temperature and solid fraction are untouched,
     * so freezing causes no jump in thermal energy; the kinetic energy it
     * had is returned, for the ledger. A frozen particle whose solid
     * fraction fell below `coherency - remelt_hysteresis` flows again (at
     * rest). Requires the solid_fraction array.
     */
    template <int dim>
    CoherencyChange
    update_coherency(Particles<dim>               &particles,
                     const SolidificationSettings &settings)
    {
      CoherencyChange change;
      if (!settings.enabled || !settings.freeze_at_coherency)
        return change;
      const double remelt =
        settings.coherency_fraction - settings.remelt_hysteresis;
      for (std::size_t i = 0; i < particles.n_particles(); ++i)
        {
          const double f_s = particles.solid_fraction[i];
          if (particles.kind[i] == ParticleKind::fluid &&
              f_s >= settings.coherency_fraction)
            {
              change.kinetic_energy_removed +=
                0.5 * particles.mass[i] * norm_square(particles.velocity[i]);
              particles.kind[i]         = ParticleKind::frozen;
              particles.velocity[i]     = Vec<dim>();
              particles.acceleration[i] = Vec<dim>();
              ++change.n_frozen;
            }
          else if (particles.kind[i] == ParticleKind::frozen && f_s < remelt)
            {
              particles.kind[i] = ParticleKind::fluid;
              ++change.n_remelted;
            }
        }
      return change;
    }
  } // namespace sph
} // namespace sphcast

#endif
