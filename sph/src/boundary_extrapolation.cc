/**
 * @file
 * The boundary particles' state before the momentum pass: pressure,
 * density and the velocity they show to the no-slip viscous term, from the
 * Shepard average over their fluid neighbours where the wall model
 * extrapolates (WallAdami2012::extrapolate()), else the resting state.
 */
#include "simulation_implementation.h"

namespace sphcast
{
  namespace sph
  {
    using namespace internal;

    template <int dim>
    void
    Simulation<dim>::Implementation::extrapolate_boundary()
    {
      for_pair_kernel([this](const auto &W) {
        for_wall_model(
          [&](const auto &wall) { boundary_extrapolation(W, wall); });
      });
    }

    // Boundary particles in cell order; they scan the fluid group only, and
    // those of cells that no fluid is near skip the scan: in a mould that
    // the melt has not reached, or deep inside a wall, they cost a load. The
    // sums are the Shepard average of Adami, Hu & Adams (2012), eqs. (22),
    // (27): kernel, pressure, density times distance, velocity; with the
    // hydrostatic correction for gravity and wall acceleration. The boundary
    // particles go to the threads in chunks of 1 024 dealt in turn: the
    // wetted walls, which do all the work, lie in a few runs of the cell
    // order (a tank's floor comes first), so two contiguous halves leave one
    // thread waiting for the other. Each particle writes only its own
    // fields: the result does not depend on the schedule.
    template <int dim>
    template <class Kernel, class Wall>
    void
    Simulation<dim>::Implementation::boundary_extrapolation(const Kernel &W,
                                                            const Wall   &wall)
    {
      const auto       &sorted  = cells.sorted_indices();
      const std::size_t b_begin = cells.group_range(1).first,
                        b_end   = cells.group_range(1).second;
      if constexpr (Wall::extrapolates)
        cells.mark_cells_near_group(fluid_cell_group, cells_near_fluid);
#pragma omp parallel for num_threads(n_threads) schedule(static, 1024)
      for (std::size_t k = b_begin; k < b_end; ++k)
        {
          const std::size_t          w = sorted[k];
          const TaitEquationOfState &e =
            eos[p.kind[w] == ParticleKind::wall ? 0 : p.material[w]];
          // A cell with no fluid in or next to it has none within the
          // support: its particles rest, as the scan would find.
          if constexpr (Wall::extrapolates)
            if (cells_near_fluid[cells.cell_of(w)])
              {
                // Wall acceleration (pistons, inlets) enters the pressure
                // extrapolation; static walls have none (and a scene without
                // moving walls skips the call, once per boundary particle).
                const Vec<dim> a_w   = piston_of.empty() && inlet_of.empty() ?
                                         Vec<dim>() :
                                         wall_acceleration(w);
                const Vec<dim> ga    = g - a_w;
                double         sum_w = 0., sum_p = 0.;
                Vec<dim>       sum_rho_r, sum_v;
                cells.for_each_neighbour_in_group(
                  w,
                  0,
                  p.position,
                  support,
                  [&](const std::size_t f, const Vec<dim> &r, const double rn) {
                    const double Wwf = W.value(rn, w, f);
                    sum_w += Wwf;
                    sum_p += p.pressure[f] * Wwf;
                    sum_rho_r += (p.density[f] * Wwf) * r;
                    sum_v += Wwf * p.velocity[f];
                  });
                if (sum_w > 0.)
                  {
                    wall.extrapolate(w, e, ga, sum_w, sum_p, sum_rho_r, sum_v);
                    continue;
                  }
              }
          // No fluid in reach, or a wall model without extrapolation: the
          // particle rests.
          p.pressure[w]            = 0.;
          p.density[w]             = e.reference_density();
          wall_viscous_velocity[w] = p.velocity[w];
        }
    }

    template void
    Simulation<2>::Implementation::extrapolate_boundary();
    template void
    Simulation<3>::Implementation::extrapolate_boundary();
  } // namespace sph
} // namespace sphcast
