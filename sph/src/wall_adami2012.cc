/**
 * @file
 * The dummy-particle walls of Adami, Hu & Adams (2012): each boundary
 * particle's pressure, density and no-slip velocity extrapolated from its
 * fluid neighbours before the momentum pass. The pair term that reads them
 * is in wall_adami2012.h; Monaghan (1994) walls, which carry no pressure,
 * get the resting values here.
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
    Simulation<dim>::Implementation::extrapolate_boundary()
    {
      for_pair_kernel([this](const auto &W) { boundary_extrapolation(W); });
    }

    // Adami, Hu & Adams (2012), eqs. (22), (27), (28): pressure and velocity
    // of each boundary particle from a Shepard average over its fluid
    // neighbours, with the hydrostatic correction for gravity and wall
    // acceleration. Monaghan walls carry no pressure.
    template <int dim>
    template <class Kernel>
    void
    Simulation<dim>::Implementation::boundary_extrapolation(const Kernel &W)
    {
      const bool  adami  = s.boundary == BoundaryModel::adami2012;
      const auto &sorted = cells.sorted_indices();
      // Boundary particles in cell order; they scan the fluid group only,
      // so one deep inside a wall costs 3^dim empty ranges.
      const std::size_t b_begin = cells.group_range(1).first,
                        b_end   = cells.group_range(1).second;
#pragma omp parallel for num_threads(n_threads) schedule(static)
      for (std::size_t k = b_begin; k < b_end; ++k)
        {
          const std::size_t w = sorted[k];
          // Wall acceleration (pistons, inlets) enters the pressure
          // extrapolation; static walls have none.
          const Vec<dim> a_w   = wall_acceleration(w);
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
          const TaitEquationOfState &e =
            eos[p.kind[w] == ParticleKind::wall ? 0 : p.material[w]];
          if (sum_w > 0. && adami)
            {
              const double pw =
                std::max(0., (sum_p + dot(ga, sum_rho_r)) / sum_w);
              p.pressure[w] = pw;
              // Tension below -B has no density; keep the wall just above it.
              p.density[w] =
                std::max(e.density(pw), 0.5 * e.reference_density());
              wall_viscous_velocity[w] =
                2. * p.velocity[w] - (1. / sum_w) * sum_v;
            }
          else
            {
              p.pressure[w]            = 0.;
              p.density[w]             = e.reference_density();
              wall_viscous_velocity[w] = p.velocity[w];
            }
        }
    }


    template void
    Simulation<2>::Implementation::extrapolate_boundary();
    template void
    Simulation<3>::Implementation::extrapolate_boundary();
  } // namespace sph
} // namespace sphcast
