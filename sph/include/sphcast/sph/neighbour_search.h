#ifndef sphcast_sph_neighbour_search_h
#define sphcast_sph_neighbour_search_h

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <sphcast/sph/vec.h>
#include <vector>

namespace sphcast
{
  namespace sph
  {
    /**
     * Cell-linked list for fixed-radius neighbour queries.
     *
     * build() bins the points into a dense grid of cubic cells of edge at
     * least the query radius by a stable counting sort (O(N + n_cells()), no
     * allocation once the arrays have grown), so it is cheap to rebuild every
     * step. A query visits the 3^dim cells around the point; rows of three
     * cells along x are contiguous in the sorted order and are scanned as one
     * range. Directions can be periodic (minimum-image distances), which the
     * Poiseuille and Couette cases need.
     *
     * Queries are const and touch no shared state, so any number of threads
     * may call for_each_neighbour() at once. Neighbours are visited in a fixed
     * order (cell, then index), which makes sums reproducible.
     */
    template <int dim>
    class CellList
    {
    public:
      /**
       * Make direction @p d periodic with period [lower, upper) [m]. Positions
       * may lie outside the period; they are wrapped when binned and pairs use
       * the minimum image. The period must hold at least three cells.
       */
      void
      set_periodicity(unsigned int d, double lower, double upper);

      /// Whether direction @p d is periodic.
      bool
      is_periodic(const unsigned int d) const
      {
        return periodic[d];
      }

      /// Period length in direction @p d [m], 0 when not periodic.
      double
      period(const unsigned int d) const
      {
        return periodic[d] ? period_length[d] : 0.;
      }

      /**
       * Bin @p x into cells of edge at least @p cell_size [m]. Queries must
       * then use a radius no larger than @p cell_size and the same @p x.
       */
      void
      build(const std::vector<Vec<dim>> &x, double cell_size);

      /**
       * Call `f(j, r_ij, |r_ij|)` for every `j != i` with `|r_ij| < radius`,
       * where `r_ij = x_i - x_j` (minimum image in periodic directions) [m].
       */
      template <class F>
      void
      for_each_neighbour(const std::size_t            i,
                         const std::vector<Vec<dim>> &x,
                         const double                 radius,
                         F                          &&f) const
      {
        visit(x[i], i, x, radius, f);
      }

      /**
       * Call `f(j, p - x_j, |p - x_j|)` for every point j with
       * `|p - x_j| < radius` [m]; @p p need not be one of the points nor lie
       * inside the grid (probes, emitters).
       */
      template <class F>
      void
      for_each_point_near(const Vec<dim>              &p,
                          const std::vector<Vec<dim>> &x,
                          const double                 radius,
                          F                          &&f) const
      {
        visit(p, static_cast<std::size_t>(-1), x, radius, f);
      }

      /// Number of cells of the current grid.
      std::size_t
      n_cells() const
      {
        return cell_start.empty() ? 0 : cell_start.size() - 1;
      }

      /**
       * Point indices sorted by cell (stable within a cell): the permutation
       * that makes neighbouring points neighbours in memory. Renumbering the
       * particle arrays with it improves cache locality of later steps.
       */
      const std::vector<std::uint32_t> &
      sorted_indices() const
      {
        return sorted;
      }

      /// Bytes held by the list.
      std::size_t
      memory_consumption() const
      {
        return (cell_start.capacity() + sorted.capacity() +
                cell_of_point.capacity() + scratch.capacity()) *
               sizeof(std::uint32_t);
      }

    private:
      std::array<bool, dim>   periodic{};
      std::array<double, dim> period_lower{};
      std::array<double, dim> period_length{};

      std::array<double, dim> lower{};
      std::array<double, dim> edge{};
      std::array<double, dim> inv_edge{};
      std::array<int, dim>    n{};
      bool                    any_periodic = false;
      double                  max_radius   = 0.;

      /// cell_start[c] .. cell_start[c+1] index `sorted` for cell c.
      std::vector<std::uint32_t> cell_start;
      std::vector<std::uint32_t> sorted;
      std::vector<std::uint32_t> cell_of_point;
      std::vector<std::uint32_t> scratch;

      int
      cell_coordinate(const Vec<dim> &p, const unsigned int d) const
      {
        double xd = p[d];
        if (periodic[d])
          xd -= period_length[d] *
                std::floor((xd - period_lower[d]) / period_length[d]);
        return static_cast<int>(std::floor((xd - lower[d]) * inv_edge[d]));
      }

      template <class F>
      void
      scan(const std::uint32_t          begin,
           const std::uint32_t          end,
           const Vec<dim>              &p,
           const std::size_t            self,
           const std::vector<Vec<dim>> &x,
           const double                 radius2,
           F                           &f) const
      {
        for (std::uint32_t k = begin; k < end; ++k)
          {
            const std::uint32_t j = sorted[k];
            Vec<dim>            r;
            double              r2 = 0;
            for (int d = 0; d < dim; ++d)
              {
                double rd = p[d] - x[j][d];
                if (any_periodic && periodic[d])
                  rd -= period_length[d] * std::round(rd / period_length[d]);
                r[d] = rd;
                r2 += rd * rd;
              }
            if (r2 < radius2 && j != self)
              f(static_cast<std::size_t>(j), r, std::sqrt(r2));
          }
      }

      template <class F>
      void
      visit(const Vec<dim>              &p,
            const std::size_t            self,
            const std::vector<Vec<dim>> &x,
            const double                 radius,
            F                           &f) const
      {
        assert(radius <= max_radius * (1. + 1e-12));
        if (sorted.empty())
          return;
        const double         radius2 = radius * radius;
        std::array<int, dim> c;
        for (unsigned int d = 0; d < dim; ++d)
          {
            c[d] = cell_coordinate(p, d);
            if (!periodic[d] && (c[d] < -1 || c[d] > n[d]))
              return;
          }

        // Cells along x: one contiguous range unless x wraps.
        const auto scan_row = [&](const std::size_t row_offset) {
          if (periodic[0])
            {
              for (int dx = -1; dx <= 1; ++dx)
                {
                  int cx = c[0] + dx;
                  cx     = cx < 0 ? cx + n[0] : (cx >= n[0] ? cx - n[0] : cx);
                  const std::size_t cell = row_offset + cx;
                  scan(cell_start[cell],
                       cell_start[cell + 1],
                       p,
                       self,
                       x,
                       radius2,
                       f);
                }
            }
          else
            {
              const int lo = std::max(c[0] - 1, 0);
              const int hi = std::min(c[0] + 1, n[0] - 1);
              if (lo > hi)
                return;
              scan(cell_start[row_offset + lo],
                   cell_start[row_offset + hi + 1],
                   p,
                   self,
                   x,
                   radius2,
                   f);
            }
        };

        const auto wrap = [&](int cd, const unsigned int d) -> int {
          if (periodic[d])
            return cd < 0 ? cd + n[d] : (cd >= n[d] ? cd - n[d] : cd);
          return (cd < 0 || cd >= n[d]) ? -1 : cd;
        };

        if constexpr (dim == 1)
          scan_row(0);
        else if constexpr (dim == 2)
          {
            for (int dy = -1; dy <= 1; ++dy)
              {
                const int cy = wrap(c[1] + dy, 1);
                if (cy >= 0)
                  scan_row(static_cast<std::size_t>(cy) * n[0]);
              }
          }
        else
          {
            for (int dz = -1; dz <= 1; ++dz)
              {
                const int cz = wrap(c[2] + dz, 2);
                if (cz < 0)
                  continue;
                for (int dy = -1; dy <= 1; ++dy)
                  {
                    const int cy = wrap(c[1] + dy, 1);
                    if (cy >= 0)
                      scan_row((static_cast<std::size_t>(cz) * n[1] + cy) *
                               n[0]);
                  }
              }
          }
      }
    };
  } // namespace sph
} // namespace sphcast

#endif
