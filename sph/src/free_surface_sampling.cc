/**
 * @file
 * Samples of the melt's free surface for the fill's indicators
 * (FreeSurfaceHistory): which particles are at the free surface, their
 * outward normal, and which open ones the melt has enclosed, against a wall
 * or against an opposed front.
 */
#include "simulation_implementation.h"

namespace sphcast
{
  namespace sph
  {
    using namespace internal;

    namespace
    {
      /**
       * A particle is at the free surface when the divergence of position,
       * sum_j V_j (x_j - x_i) . grad W_ij, is below this share of dim (Lee
       * et al. 2008, J. Comput. Phys. 227: 1.5 in 2D). Inside a melt the sum
       * is dim; a flat surface's first row misses about half of every
       * direction's share (about dim/2), and the rows below it are not
       * flagged (FreeSurfaceHistory.RestingPoolExposesItsTopRowOnly).
       */
      constexpr double surface_divergence_share = 0.75;
      /// Normals more opposed than this cosine belong to two fronts.
      constexpr double opposed_cosine = -0.5;
    } // namespace

    template <int dim>
    void
    Simulation<dim>::Implementation::sample_free_surface()
    {
      for_pair_kernel([this](const auto &W) { sample_free_surface(W); });
      motion_since_surface_sample = 0.;
    }

    template <int dim>
    template <class Kernel>
    void
    Simulation<dim>::Implementation::sample_free_surface(const Kernel &W)
    {
      FreeSurfaceHistory<dim> &H = *surface_history;
      H.reserve_ids(p.next_id);
      const std::size_t n = p.n_particles();
      const auto       &x = p.position;
      // Adami's dummy walls fill the support behind the wall, so a melt
      // particle on a wall reads a complete sum; Monaghan's single row does
      // not, and there the walls are left out (a melt on such a wall then
      // reads as surface, as for the interior summation).
      const bool   walls_complete = s.boundary != BoundaryModel::monaghan1994;
      const double threshold      = surface_divergence_share * dim;
      std::vector<char>     surface(n, 0);
      std::vector<Vec<dim>> normal(n);
#pragma omp parallel for num_threads(n_threads) schedule(static)
      for (std::size_t i = 0; i < n; ++i)
        {
          if (p.kind[i] != ParticleKind::fluid)
            continue;
          double   div = 0.;
          Vec<dim> grad;
          auto     add = [&](const std::size_t j,
                         const double      V,
                         const Vec<dim>   &r,
                         const double      rn) {
            const double F = W.gradient_factor(rn, i, j);
            div -= V * F * rn * rn;
            grad += (V * F) * r;
          };
          cells.for_each_neighbour_in_group(
            i,
            fluid_cell_group,
            x,
            support,
            [&](const std::size_t j, const Vec<dim> &r, const double rn) {
              add(j, p.mass[j] / p.density[j], r, rn);
            });
          // Frozen melt and inlet particles are melt; walls are the mould.
          cells.for_each_neighbour_in_group(
            i,
            boundary_cell_group,
            x,
            support,
            [&](const std::size_t j, const Vec<dim> &r, const double rn) {
              if (p.kind[j] != ParticleKind::wall)
                add(j, p.mass[j] / p.density[j], r, rn);
              else if (walls_complete)
                add(j, V0, r, rn);
            });
          surface[i]     = div < threshold;
          const double g = norm(grad);
          if (g > 0.)
            normal[i] = (-1. / g) * grad;
        }

      // The open particles no longer at the surface: enclosed when no
      // particle within the support is at the surface; a meeting when melt
      // ahead of the last normal, flowing or frozen, was itself at the
      // surface facing back.
      std::vector<char> enclosed(n, 0), met(n, 0);
#pragma omp parallel for num_threads(n_threads) schedule(static)
      for (std::size_t i = 0; i < n; ++i)
        {
          if (p.kind[i] != ParticleKind::fluid || surface[i])
            continue;
          const auto &ri = H.record(p.id[i]);
          if (!ri.open)
            continue;
          bool closed = true, opposed = false;
          cells.for_each_neighbour_in_group(
            i,
            fluid_cell_group,
            x,
            support,
            [&](const std::size_t j, const Vec<dim> &r, const double) {
              if (surface[j])
                closed = false;
              const auto &rj = H.record(p.id[j]);
              if (rj.ever_at_surface && dot(r, ri.normal) < 0. &&
                  dot(ri.normal, rj.normal) < opposed_cosine)
                opposed = true;
            });
          // A front may also meet melt that froze at its own surface: the
          // cold shut proper.
          if (closed && !opposed)
            cells.for_each_neighbour_in_group(
              i,
              boundary_cell_group,
              x,
              support,
              [&](const std::size_t j, const Vec<dim> &r, const double) {
                if (p.kind[j] != ParticleKind::frozen)
                  return;
                const auto &rj = H.record(p.id[j]);
                if (rj.ever_at_surface && dot(r, ri.normal) < 0. &&
                    dot(ri.normal, rj.normal) < opposed_cosine)
                  opposed = true;
              });
          enclosed[i] = closed;
          met[i]      = closed && opposed;
        }

      std::vector<typename FreeSurfaceHistory<dim>::Sample> samples;
      samples.reserve(n);
      const bool heat  = p.heat_enabled;
      const bool solid = p.solidification_enabled;
      for (std::size_t i = 0; i < n; ++i)
        if (p.kind[i] == ParticleKind::fluid)
          samples.push_back({p.id[i],
                             surface[i] != 0,
                             normal[i],
                             enclosed[i] != 0,
                             met[i] != 0,
                             x[i],
                             heat ? p.temperature[i] : nan,
                             solid ? p.solid_fraction[i] : nan});
      H.update(time, samples);
    }

    template <int dim>
    const FreeSurfaceHistory<dim> *
    Simulation<dim>::free_surface_history() const
    {
      return impl->surface_history.get();
    }

    template <int dim>
    void
    Simulation<dim>::record_free_surface()
    {
      Implementation &I = *impl;
      if (I.surface_history && I.flow_active())
        {
          if (!I.cells_valid)
            I.build_cells();
          I.sample_free_surface();
        }
    }

    template void
    Simulation<2>::Implementation::sample_free_surface();
    template void
    Simulation<3>::Implementation::sample_free_surface();
    template const FreeSurfaceHistory<2> *
    Simulation<2>::free_surface_history() const;
    template const FreeSurfaceHistory<3> *
    Simulation<3>::free_surface_history() const;
    template void
    Simulation<2>::record_free_surface();
    template void
    Simulation<3>::record_free_surface();
  } // namespace sph
} // namespace sphcast
