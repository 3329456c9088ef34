#ifndef sphcast_sph_neighbour_search_h
#define sphcast_sph_neighbour_search_h

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <sphcast/sph/vec.h>
#include <utility>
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
     * Points can be split into groups (build() with a group function): the
     * sort key is (group, cell), so each group is one contiguous range of
     * sorted_indices() in cell order, and a query can visit one group only.
     * Simulation puts the fluid in group 0 and the boundary particles in
     * group 1: the fluid loops then need no test of the neighbour's kind,
     * and a wall particle's extrapolation scans fluid cells only (most wall
     * particles have none near them).
     *
     * Queries are const and touch no shared state, so any number of threads
     * may call for_each_neighbour() at once. Neighbours are visited in a fixed
     * order (group, cell, then index), which makes sums reproducible.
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
       * As build(x, cell_size), with point i in group `group_of(i)`, a value
       * in [0, @p n_groups). The points' cells are found on @p n_threads
       * OpenMP threads (0 and 1: serially; `group_of` must be safe to call
       * from several); the list is the same for any thread count.
       */
      template <class GroupOf>
      void
      build(const std::vector<Vec<dim>> &x,
            const double                 cell_size,
            const unsigned int           n_groups,
            const GroupOf               &group_of,
            const unsigned int           n_threads = 1)
      {
        const std::size_t total = make_grid(x, cell_size, n_threads);
        groups                  = n_groups;
        cells_per_group         = total;
        cell_start.assign(n_groups * total + 1, 0);
        cell_of_point.resize(x.size());
        const std::ptrdiff_t n_points = x.size();
        // Finding a point's cell is most of the build: it runs in parallel;
        // the counts and the scatter stay serial (one pass each, in point
        // order, so that the list does not depend on the threads).
#pragma omp parallel for num_threads(n_threads) if (n_threads > 1) \
  schedule(static)
        for (std::ptrdiff_t i = 0; i < n_points; ++i)
          {
            const std::size_t g = group_of(i);
            assert(g < n_groups);
            cell_of_point[i] =
              static_cast<std::uint32_t>(g * total + cell_index(x[i]));
          }
        for (const std::uint32_t c : cell_of_point)
          ++cell_start[c + 1];
        finish_sort();
      }

      /// Number of groups of the last build().
      unsigned int
      n_groups() const
      {
        return groups;
      }

      /**
       * Positions [first, second) in sorted_indices() of group @p g: its
       * points in cell order.
       */
      std::pair<std::size_t, std::size_t>
      group_range(const unsigned int g) const
      {
        if (g >= groups || sorted.empty())
          return {0, 0};
        return {cell_start[g * cells_per_group],
                cell_start[(g + 1) * cells_per_group]};
      }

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

      /**
       * As for_each_neighbour(), over the points of group @p g only.
       */
      template <class F>
      void
      for_each_neighbour_in_group(const std::size_t            i,
                                  const unsigned int           g,
                                  const std::vector<Vec<dim>> &x,
                                  const double                 radius,
                                  F                          &&f) const
      {
        if (g < groups)
          visit_group(x[i], i, 0, g, x, radius, f);
      }

      /**
       * Each pair once: for the point at position @p k of sorted_indices(),
       * call `f(j, r_ij, |r_ij|)` for the neighbours j of its group that
       * come after it in sorted_indices() (i = sorted_indices()[k]). Looping
       * k over a group's range visits every pair of that group exactly
       * once, in a fixed order, for symmetric (i < j) pair sums.
       */
      template <class F>
      void
      for_each_later_neighbour(const std::size_t            k,
                               const std::vector<Vec<dim>> &x,
                               const double                 radius,
                               F                          &&f) const
      {
        const std::uint32_t i = sorted[k];
        visit_group(x[i],
                    i,
                    static_cast<std::uint32_t>(k + 1),
                    group_of_position(k),
                    x,
                    radius,
                    f);
      }

      /// Number of cells of the current grid.
      std::size_t
      n_cells() const
      {
        return cells_per_group;
      }

      /**
       * The cell that point @p i was binned into by the last build(), in
       * [0, n_cells()) whatever its group.
       */
      std::size_t
      cell_of(const std::size_t i) const
      {
        return cell_of_point[i] % cells_per_group;
      }

      /**
       * Set @p near[c], for every cell c, to whether a point of group @p g
       * lies in c or in one of the 3^dim cells around it (periodic
       * directions wrapped). A point of cell c has no neighbour of group g
       * within the cell size where near[c] is 0, so a pass over points that
       * looks for neighbours of that group can skip them at one load each:
       * wall particles far from any melt cost nothing that way.
       */
      void
      mark_cells_near_group(const unsigned int         g,
                            std::vector<std::uint8_t> &near) const;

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
      bool                    any_periodic    = false;
      double                  max_radius      = 0.;
      unsigned int            groups          = 1;
      std::size_t             cells_per_group = 0;

      /// cell_start[g n_cells + c] .. cell_start[g n_cells + c + 1] index
      /// `sorted` for cell c of group g.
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

      /// Set up the grid for @p x; returns the number of cells.
      std::size_t
      make_grid(const std::vector<Vec<dim>> &x,
                double                       cell_size,
                unsigned int                 n_threads = 1);

      /// Prefix sum of the counts in cell_start and stable scatter into
      /// `sorted`, by the keys in cell_of_point.
      void
      finish_sort();

      /// Cell of @p p, clamped into the grid (round-off at the edge).
      std::size_t
      cell_index(const Vec<dim> &p) const
      {
        std::size_t c = 0;
        for (int d = dim - 1; d >= 0; --d)
          {
            const int cd = std::clamp(cell_coordinate(p, d), 0, n[d] - 1);
            c            = c * n[d] + cd;
          }
        return c;
      }

      unsigned int
      group_of_position(const std::size_t k) const
      {
        unsigned int g = 0;
        while (g + 1 < groups && k >= cell_start[(g + 1) * cells_per_group])
          ++g;
        return g;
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
        if constexpr (dim == 3)
          if (!any_periodic)
            {
              scan_filtered(begin, end, p, self, x, radius2, f);
              return;
            }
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

      /**
       * scan() in two passes: a branch-free filter of the candidates into a
       * small buffer, then f on the hits in the same order. In 3D five of
       * six candidates of the 27 cells lie outside the radius, and the test
       * inside the physics loop mispredicts; filtering first gives 4-5 %
       * of the whole step at 1.35e6 particles (docs/performance.md). In 2D
       * (a third of the candidates are hits) it is 15 % slower, so 2D keeps
       * the single pass.
       */
      template <class F>
      void
      scan_filtered(const std::uint32_t          begin,
                    const std::uint32_t          end,
                    const Vec<dim>              &p,
                    const std::size_t            self,
                    const std::vector<Vec<dim>> &x,
                    const double                 radius2,
                    F                           &f) const
      {
        constexpr std::uint32_t chunk = 64;
        std::uint32_t           hit[chunk];
        double                  hit_r2[chunk];
        for (std::uint32_t k0 = begin; k0 < end; k0 += chunk)
          {
            const std::uint32_t k1    = std::min(end, k0 + chunk);
            std::uint32_t       n_hit = 0;
            for (std::uint32_t k = k0; k < k1; ++k)
              {
                const std::uint32_t j  = sorted[k];
                double              r2 = 0;
                for (int d = 0; d < dim; ++d)
                  {
                    const double rd = p[d] - x[j][d];
                    r2 += rd * rd;
                  }
                hit[n_hit]    = j;
                hit_r2[n_hit] = r2;
                n_hit += (r2 < radius2) & (j != self);
              }
            for (std::uint32_t m = 0; m < n_hit; ++m)
              {
                const std::uint32_t j = hit[m];
                Vec<dim>            r;
                for (int d = 0; d < dim; ++d)
                  r[d] = p[d] - x[j][d];
                f(static_cast<std::size_t>(j), r, std::sqrt(hit_r2[m]));
              }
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
        for (unsigned int g = 0; g < groups; ++g)
          visit_group(p, self, 0, g, x, radius, f);
      }

      /// The points of group @p g near @p p at sorted positions >= @p first.
      template <class F>
      void
      visit_group(const Vec<dim>              &p,
                  const std::size_t            self,
                  const std::uint32_t          first,
                  const unsigned int           g,
                  const std::vector<Vec<dim>> &x,
                  const double                 radius,
                  F                           &f) const
      {
        assert(radius <= max_radius * (1. + 1e-12));
        if (sorted.empty())
          return;
        const std::uint32_t *start   = cell_start.data() + g * cells_per_group;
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
                  scan(std::max(start[cell], first),
                       start[cell + 1],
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
              scan(std::max(start[row_offset + lo], first),
                   start[row_offset + hi + 1],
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
