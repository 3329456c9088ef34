/**
 * @file
 * Pistons and other moving walls: piston particles move rigidly at their
 * speed table's value at mid-step, and every moving wall (pistons, inlet
 * buffers at a varying speed) reports its acceleration to the dummy walls'
 * pressure extrapolation.
 */
#include "simulation_implementation.h"

#include <sphcast/sph/time_table.h>

namespace sphcast
{
  namespace sph
  {
    using namespace internal;

    template <int dim>
    void
    Simulation<dim>::Implementation::move_pistons(const double dt)
    {
      const std::size_t n = p.n_particles();
      for (std::size_t k = 0; k < s.pistons.size(); ++k)
        {
          const auto    &pi    = s.pistons[k];
          const Vec<dim> e     = unit<dim>(to_vec<dim>(pi.direction));
          const double   v_mid = table_value(pi.speed_table, time + 0.5 * dt);
          for (std::size_t i = 0; i < n; ++i)
            if (piston_of[i] == k + 1)
              {
                p.position[i] += (v_mid * dt) * e;
                p.velocity[i] = v_mid * e;
              }
        }
    }

    // Wall acceleration (pistons, inlet buffers at a varying speed) enters
    // the dummy walls' pressure extrapolation; static walls have none.
    template <int dim>
    Vec<dim>
    Simulation<dim>::Implementation::wall_acceleration(
      const std::size_t w) const
    {
      Vec<dim> a_w;
      if (!piston_of.empty() && piston_of[w] > 0)
        {
          const auto &pi = s.pistons[piston_of[w] - 1];
          a_w            = table_slope(pi.speed_table, time) *
                unit<dim>(to_vec<dim>(pi.direction));
        }
      else if (!inlet_of.empty() && inlet_of[w] > 0 &&
               s.inlets[inlet_of[w] - 1].flow_rate <= 0.)
        a_w = table_slope(s.inlets[inlet_of[w] - 1].speed_table, time) *
              inlets[inlet_of[w] - 1].n;
      return a_w;
    }

    template void
    Simulation<2>::Implementation::move_pistons(double);
    template Vec<2>
      Simulation<2>::Implementation::wall_acceleration(std::size_t) const;
    template void
    Simulation<3>::Implementation::move_pistons(double);
    template Vec<3>
      Simulation<3>::Implementation::wall_acceleration(std::size_t) const;
  } // namespace sph
} // namespace sphcast
