#include <algorithm>
#include <array>
#include <limits>
#include <sphcast/sph/neighbour_search.h>
#include <stdexcept>
#include <string>

namespace sphcast
{
  namespace sph
  {
    template <int dim>
    void
    CellList<dim>::set_periodicity(const unsigned int d,
                                   const double       lower_bound,
                                   const double       upper_bound)
    {
      if (d >= static_cast<unsigned int>(dim) || !(upper_bound > lower_bound))
        throw std::invalid_argument(
          "CellList::set_periodicity: bad direction or empty period");
      periodic[d]      = true;
      period_lower[d]  = lower_bound;
      period_length[d] = upper_bound - lower_bound;
      any_periodic     = true;
    }

    template <int dim>
    std::size_t
    CellList<dim>::make_grid(const std::vector<Vec<dim>> &x,
                             const double                 cell_size,
                             const unsigned int           n_threads)
    {
      if (!(cell_size > 0.))
        throw std::invalid_argument("CellList::build: cell size must be > 0");
      if (x.size() >= std::numeric_limits<std::uint32_t>::max())
        throw std::length_error("CellList::build: more than 2^32 points");
      max_radius                 = cell_size;
      const std::size_t n_points = x.size();

      // Grid: the bounding box in open directions, the period in periodic
      // ones (edge stretched so that a whole number of cells fills it).
      std::array<double, dim> upper;
      for (int d = 0; d < dim; ++d)
        {
          lower[d] = std::numeric_limits<double>::max();
          upper[d] = std::numeric_limits<double>::lowest();
        }
      // The bounding box: min and max do not depend on the order, so the
      // threads' boxes merge into the same box for any thread count.
      const std::ptrdiff_t n_x = x.size();
#pragma omp parallel num_threads(n_threads) if (n_threads > 1)
      {
        std::array<double, dim> lo, hi;
        lo.fill(std::numeric_limits<double>::max());
        hi.fill(std::numeric_limits<double>::lowest());
#pragma omp for schedule(static) nowait
        for (std::ptrdiff_t i = 0; i < n_x; ++i)
          for (int d = 0; d < dim; ++d)
            {
              lo[d] = std::min(lo[d], x[i][d]);
              hi[d] = std::max(hi[d], x[i][d]);
            }
#pragma omp critical(sphcast_cell_list_box)
        for (int d = 0; d < dim; ++d)
          {
            lower[d] = std::min(lower[d], lo[d]);
            upper[d] = std::max(upper[d], hi[d]);
          }
      }
      std::size_t total = 1;
      for (int d = 0; d < dim; ++d)
        {
          if (periodic[d])
            {
              lower[d] = period_lower[d];
              n[d]     = static_cast<int>(period_length[d] / cell_size);
              if (n[d] < 3)
                throw std::invalid_argument(
                  "CellList: a periodic direction must hold at least three "
                  "cells of the support radius (period " +
                  std::to_string(period_length[d]) + " m)");
              edge[d] = period_length[d] / n[d];
            }
          else
            {
              if (n_points == 0)
                lower[d] = upper[d] = 0.;
              edge[d] = cell_size;
              n[d]    = static_cast<int>((upper[d] - lower[d]) / cell_size) + 1;
            }
          inv_edge[d] = 1. / edge[d];
          total *= static_cast<std::size_t>(n[d]);
        }
      if (total > std::numeric_limits<std::uint32_t>::max() / 4)
        throw std::length_error(
          "CellList::build: the grid needs more than 2^30 cells; the points "
          "are spread far wider than the cell size");
      return total;
    }

    template <int dim>
    void
    CellList<dim>::finish_sort()
    {
      const std::size_t n_keys = cell_start.size() - 1;
      for (std::size_t c = 0; c < n_keys; ++c)
        cell_start[c + 1] += cell_start[c];
      sorted.resize(cell_of_point.size());
      // Stable scatter: a running cursor per cell, kept in a copy of the
      // start offsets so that cell_start stays valid.
      std::vector<std::uint32_t> &cursor = scratch;
      cursor.assign(cell_start.begin(), cell_start.end() - 1);
      for (std::size_t i = 0; i < cell_of_point.size(); ++i)
        sorted[cursor[cell_of_point[i]]++] = static_cast<std::uint32_t>(i);
    }

    template <int dim>
    void
    CellList<dim>::mark_cells_near_group(const unsigned int         g,
                                         std::vector<std::uint8_t> &near) const
    {
      near.assign(cells_per_group, 0);
      if (g >= groups || sorted.empty())
        return;
      const std::uint32_t *start = cell_start.data() + g * cells_per_group;
      for (std::size_t c = 0; c < cells_per_group; ++c)
        {
          if (start[c + 1] == start[c])
            continue;
          // Coordinates of c, x fastest (cell_index()).
          std::array<int, dim> cc;
          std::size_t          rest = c;
          for (int d = 0; d < dim; ++d)
            {
              cc[d] = static_cast<int>(rest % static_cast<std::size_t>(n[d]));
              rest /= static_cast<std::size_t>(n[d]);
            }
          // Every offset in {-1, 0, 1}^dim, the first direction fastest.
          std::array<int, dim> offset;
          offset.fill(-1);
          for (bool more = true; more;)
            {
              std::size_t neighbour = 0;
              bool        inside    = true;
              for (int d = dim - 1; d >= 0; --d)
                {
                  int cd = cc[d] + offset[d];
                  if (periodic[d])
                    cd = cd < 0 ? cd + n[d] : (cd >= n[d] ? cd - n[d] : cd);
                  else if (cd < 0 || cd >= n[d])
                    inside = false;
                  neighbour = neighbour * n[d] + (inside ? cd : 0);
                }
              if (inside)
                near[neighbour] = 1;
              int d = 0;
              while (d < dim && ++offset[d] > 1)
                offset[d++] = -1;
              more = d < dim;
            }
        }
    }

    template <int dim>
    void
    CellList<dim>::build(const std::vector<Vec<dim>> &x, const double cell_size)
    {
      build(x, cell_size, 1, [](const std::size_t) { return 0u; });
    }

    template class CellList<1>;
    template class CellList<2>;
    template class CellList<3>;
  } // namespace sph
} // namespace sphcast
