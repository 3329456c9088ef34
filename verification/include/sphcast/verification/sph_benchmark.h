#ifndef sphcast_sph_benchmark_h
#define sphcast_sph_benchmark_h

#include <cstddef>

namespace sphcast
{
  namespace sph
  {
    /// One measurement of the full WCSPH step.
    struct SphBenchRow
    {
      int         dim;
      std::size_t n_particles;
      unsigned    threads;
      /// (all particles) x steps / wall second [1/s].
      double particle_steps_per_second;
      /// Neighbour pairs visited by the momentum loop per wall second [1/s].
      double interactions_per_second;
      /// Memory held per particle [bytes].
      double bytes_per_particle;
    };

    /**
     * Time @p n_steps steps of a dam break (water column 1 x 2 in a 4 x 2.5
     * tank, Adami walls, Cleary viscosity, delta-SPH, cubic spline at
     * h = 1.3 dp, support 2.6 dp) with about @p target_particles particles on
     * @p threads OpenMP threads. The first 5 steps are warm-up.
     */
    SphBenchRow
    benchmark_dam_break(int         dim,
                        std::size_t target_particles,
                        unsigned    n_steps,
                        unsigned    threads);
  } // namespace sph
} // namespace sphcast

#endif
