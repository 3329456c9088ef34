/**
 * @file
 * The footprints of the mould wall particles on the cavity wall
 * (InterfaceFootprints).
 */
#include <limits>
#include <sphcast/coupling/interface_footprints.h>
#include <sphcast/sph/neighbour_search.h>

namespace sphcast
{
  namespace coupling
  {
    template <int dim>
    InterfaceFootprints<dim>::InterfaceFootprints(
      const std::vector<sph::Vec<dim>>              &particle,
      const std::vector<unsigned int>               &nearest_point,
      const std::vector<std::array<double, dim>>    &points,
      const std::vector<double>                     &weights,
      const double                                   dp,
      const std::array<bool, dim>                   &periodic,
      const std::pair<sph::Vec<dim>, sph::Vec<dim>> &period)
    {
      const std::size_t n = particle.size();
      // The particle nearest to each interface point (within two spacings:
      // a first-row particle lies dp/2 behind the wall and at most
      // sqrt(dim - 1) dp/2 to the side).
      const double       radius = 2. * dp;
      sph::CellList<dim> cells;
      for (int d = 0; d < dim; ++d)
        if (periodic[d])
          cells.set_periodicity(d, period.first[d], period.second[d]);
      cells.build(particle, radius);
      constexpr long    none = -1;
      std::vector<long> owner(points.size(), none);
      for (std::size_t q = 0; q < points.size(); ++q)
        {
          sph::Vec<dim> x;
          for (int d = 0; d < dim; ++d)
            x[d] = points[q][d];
          double best = std::numeric_limits<double>::infinity();
          cells.for_each_point_near(
            x,
            particle,
            radius,
            [&](const std::size_t j, const sph::Vec<dim> &, const double r) {
              // Ties (a point midway between two columns) go to the lower
              // index, so the result does not depend on the visiting order.
              if (r < best || (r == best && static_cast<long>(j) < owner[q]))
                {
                  best     = r;
                  owner[q] = static_cast<long>(j);
                }
            });
        }
      // Each particle's footprint points, grouped by owner.
      std::vector<std::size_t> first(n + 1, 0);
      for (const long o : owner)
        if (o != none)
          ++first[o + 1];
      for (std::size_t s = 0; s < n; ++s)
        first[s + 1] += first[s];
      std::vector<unsigned int> owned(first[n]);
      {
        std::vector<std::size_t> fill(first.begin(), first.end() - 1);
        for (std::size_t q = 0; q < points.size(); ++q)
          if (owner[q] != none)
            owned[fill[owner[q]]++] = static_cast<unsigned int>(q);
      }

      start.assign(1, 0);
      for (std::size_t s = 0; s < n; ++s)
        {
          const long o = owner[nearest_point[s]];
          double     w = 0.;
          if (o != none)
            for (std::size_t k = first[o]; k < first[o + 1]; ++k)
              w += weights[owned[k]];
          if (o == none || !(w > 0.))
            {
              point.push_back(nearest_point[s]);
              share.push_back(1.);
              ++n_fallback;
            }
          else
            for (std::size_t k = first[o]; k < first[o + 1]; ++k)
              {
                point.push_back(owned[k]);
                share.push_back(weights[owned[k]] / w);
              }
          start.push_back(point.size());
        }
    }

    template class InterfaceFootprints<2>;
    template class InterfaceFootprints<3>;
  } // namespace coupling
} // namespace sphcast
