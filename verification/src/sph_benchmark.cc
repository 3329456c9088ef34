#include <chrono>
#include <cmath>
#include <sphcast/sph/simulation.h>
#include <sphcast/verification/sph_benchmark.h>
#include <stdexcept>

namespace sphcast
{
  namespace sph
  {
    namespace
    {
      template <int dim>
      SphBenchRow
      run(const std::size_t target,
          const unsigned    n_steps,
          const unsigned    threads)
      {
        // Column a x 2a (x a in 3D) in a tank 4a x 2.5a (x a): fluid plus
        // three wall layers; solve for dp from the target count.
        const double  a = 0.1;
        SceneSettings s;
        s.dimension               = dim;
        s.n_threads               = threads;
        const double fluid_volume = dim == 2 ? 2 * a * a : 2 * a * a * a;
        s.particle_spacing = std::pow(fluid_volume / (0.8 * target), 1. / dim);
        Point3 tank_hi{4 * a, 2.5 * a, a}, col_hi{a, 2 * a, a};
        if (dim == 2)
          tank_hi[2] = col_hi[2] = 0.;
        s.containers.push_back({Box{{0, 0, 0}, tank_hi}, false});
        s.fluid_blocks.push_back({Box{{0, 0, 0}, col_hi}, 0, {}});
        if (dim == 3)
          s.gravity = {0, -9.81, 0};
        Simulation<dim> sim(s);
        for (int k = 0; k < 5; ++k)
          sim.step();
        std::size_t pairs = 0;
        const auto  t0    = std::chrono::steady_clock::now();
        for (unsigned k = 0; k < n_steps; ++k)
          {
            sim.step();
            pairs += sim.n_interactions();
          }
        const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
            .count();
        SphBenchRow r;
        r.dim         = dim;
        r.n_particles = sim.particles().n_particles();
        r.threads     = threads;
        r.particle_steps_per_second =
          static_cast<double>(r.n_particles) * n_steps / wall;
        r.interactions_per_second = pairs / wall;
        r.bytes_per_particle      = sim.bytes_per_particle();
        return r;
      }
    } // namespace

    SphBenchRow
    benchmark_dam_break(const int         dim,
                        const std::size_t target_particles,
                        const unsigned    n_steps,
                        const unsigned    threads)
    {
      if (dim == 2)
        return run<2>(target_particles, n_steps, threads);
      if (dim == 3)
        return run<3>(target_particles, n_steps, threads);
      throw std::invalid_argument("benchmark_dam_break: dim must be 2 or 3");
    }
  } // namespace sph
} // namespace sphcast
