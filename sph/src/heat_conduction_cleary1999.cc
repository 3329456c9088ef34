#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <omp.h>
#include <sphcast/sph/heat/heat_conduction_cleary1999.h>
#include <sphcast/sph/kernels/kernel_cubic_spline_monaghan1992.h>
#include <sphcast/sph/kernels/kernel_wendland1995.h>
#include <stdexcept>

namespace sphcast
{
  namespace sph
  {
    namespace
    {
      /// Fewest particles per thread of a parallel pair pass: below it a
      /// parallel region's fork and barrier cost more than the work they
      /// share (and on a loaded machine a barrier waits for a descheduled
      /// thread).
      constexpr std::size_t min_particles_per_thread = 2048;

      /// Solve the symmetric positive definite `M g = b` in place of b; falls
      /// back to `b / (tr M / dim)` when M is near singular (a particle with
      /// neighbours on a line only).
      template <int dim>
      Vec<dim>
      solve_symmetric(const std::array<std::array<double, dim>, dim> &M,
                      const Vec<dim>                                 &b)
      {
        double trace = 0;
        for (int d = 0; d < dim; ++d)
          trace += M[d][d];
        Vec<dim> g;
        if (!(trace > 0.))
          return g;
        const double scale = trace / dim;
        if constexpr (dim == 1)
          {
            g[0] = b[0] / M[0][0];
            return g;
          }
        else if constexpr (dim == 2)
          {
            const double det = M[0][0] * M[1][1] - M[0][1] * M[1][0];
            if (det > 1e-6 * scale * scale)
              {
                g[0] = (M[1][1] * b[0] - M[0][1] * b[1]) / det;
                g[1] = (M[0][0] * b[1] - M[1][0] * b[0]) / det;
                return g;
              }
          }
        else
          {
            const double c00 = M[1][1] * M[2][2] - M[1][2] * M[2][1];
            const double c01 = M[1][2] * M[2][0] - M[1][0] * M[2][2];
            const double c02 = M[1][0] * M[2][1] - M[1][1] * M[2][0];
            const double det = M[0][0] * c00 + M[0][1] * c01 + M[0][2] * c02;
            if (det > 1e-6 * scale * scale * scale)
              {
                const double c10 = M[0][2] * M[2][1] - M[0][1] * M[2][2];
                const double c11 = M[0][0] * M[2][2] - M[0][2] * M[2][0];
                const double c12 = M[0][1] * M[2][0] - M[0][0] * M[2][1];
                const double c20 = M[0][1] * M[1][2] - M[0][2] * M[1][1];
                const double c21 = M[0][2] * M[1][0] - M[0][0] * M[1][2];
                const double c22 = M[0][0] * M[1][1] - M[0][1] * M[1][0];
                g[0]             = (c00 * b[0] + c10 * b[1] + c20 * b[2]) / det;
                g[1]             = (c01 * b[0] + c11 * b[1] + c21 * b[2]) / det;
                g[2]             = (c02 * b[0] + c12 * b[1] + c22 * b[2]) / det;
                return g;
              }
          }
        return (1. / scale) * b;
      }

      /// A heat-transfer-coefficient wall neighbour, kept until the wall
      /// normal at i is known.
      template <int dim>
      struct WallPair
      {
        std::size_t j;
        Vec<dim>    r_ij;
        double      r;
        double      F;
      };
    } // namespace



    template <int dim>
    HeatConductionCleary1999<dim>::HeatConductionCleary1999(
      const double        h,
      const ThermalKernel kernel)
      : h(h)
      , kernel(kernel)
    {
      if (!(h > 0.))
        throw std::invalid_argument(
          "heat conduction: smoothing length must be positive");
    }



    template <int dim>
    unsigned int
    HeatConductionCleary1999<dim>::team_size(const std::size_t n) const
    {
      const std::size_t max_threads =
        n_threads > 0 ? n_threads : omp_get_max_threads();
      return static_cast<unsigned int>(std::max<std::size_t>(
        1, std::min(max_threads, n / min_particles_per_thread)));
    }



    template <int dim>
    void
    HeatConductionCleary1999<dim>::compute(
      const Particles<dim>              &particles,
      const CellList<dim>               &cells,
      const std::vector<ThermalRole>    &role,
      const std::vector<double>         &conductivity,
      const std::vector<double>         &kirchhoff,
      const std::vector<double>         &wall_htc,
      const std::vector<std::uint8_t>   &want_gradient,
      std::vector<double>               &heat_rate,
      std::vector<double>               &wall_heat_rate,
      std::vector<Vec<dim>>             &gradient,
      std::vector<CoupledWallPair<dim>> *coupled_pairs) const
    {
      const auto with_kernel = [&](const auto &w) {
        compute_with(w,
                     particles,
                     cells,
                     role,
                     conductivity,
                     kirchhoff,
                     wall_htc,
                     want_gradient,
                     heat_rate,
                     wall_heat_rate,
                     gradient,
                     coupled_pairs);
      };
      if (kernel == ThermalKernel::cubic_spline_monaghan1992)
        with_kernel(CubicSplineKernel<dim>(h));
      else
        with_kernel(WendlandC2Kernel<dim>(h));
    }



    template <int dim>
    template <class Kernel>
    void
    HeatConductionCleary1999<dim>::compute_with(
      const Kernel                      &w,
      const Particles<dim>              &particles,
      const CellList<dim>               &cells,
      const std::vector<ThermalRole>    &role,
      const std::vector<double>         &conductivity,
      const std::vector<double>         &kirchhoff,
      const std::vector<double>         &wall_htc,
      const std::vector<std::uint8_t>   &want_gradient,
      std::vector<double>               &heat_rate,
      std::vector<double>               &wall_heat_rate,
      std::vector<Vec<dim>>             &gradient,
      std::vector<CoupledWallPair<dim>> *coupled_pairs) const
    {
      const std::size_t n = particles.n_particles();
      heat_rate.assign(n, 0.);
      wall_heat_rate.assign(n, 0.);
      const auto &sorted = cells.sorted_indices();
      if (sorted.size() != n)
        throw std::logic_error(
          "heat conduction: the cell list was not built on these particles");
      bool any_gradient = false;
      for (const std::uint8_t g : want_gradient)
        any_gradient = any_gradient || g;
      if (any_gradient)
        gradient.resize(n);

      const double     radius = w.support_radius();
      const double     eta2   = 0.01 * h * h;
      const auto      &x      = particles.position;
      const auto      &T      = particles.temperature;
      const auto      &mat    = particles.material;
      constexpr double inf    = std::numeric_limits<double>::infinity();
      // K of a fixed-temperature wall pair: 4 k_i, as series law with
      // k_j = h = inf.
      const auto fixed_wall_conductance = [](const double k) {
        return series_pair_conductance(k, inf, inf, 0.);
      };

      volume.resize(n);
      bool any_htc = false;
      for (std::size_t i = 0; i < n; ++i)
        {
          volume[i] = particles.mass[i] / particles.density[i];
          any_htc   = any_htc || role[i] == ThermalRole::htc_wall;
        }

      // Accumulator layout per thread: q (n), q_wall (n), then per
      // particle the moments of the corrected gradient when wanted: b
      // (dim) and the upper triangle of M (dim (dim + 1)/2).
      constexpr std::size_t n_moments = dim + dim * (dim + 1) / 2;
      const std::size_t     block  = n * (2 + (any_gradient ? n_moments : 0));
      const unsigned int    n_team = team_size(n);
      // Each thread zeroes its own block in the parallel region below.
      thread_sums.resize(n_team * block);
      const bool collect = coupled_pairs != nullptr;
      if (collect)
        {
          coupled_pairs->clear();
          thread_pairs.resize(n_team);
          for (auto &list : thread_pairs)
            list.clear();
        }
      std::vector<int> thread_groups(collect ? 2 * n_team : 0);
      // The pair loop's chunks (below) and where each begins in its
      // thread's list of coupled pairs: the lists are merged chunk by chunk,
      // into the order of one thread.
      constexpr std::size_t    chunk    = 256;
      const std::size_t        n_chunks = (n + chunk - 1) / chunk;
      std::vector<std::size_t> chunk_begin(collect ? n_chunks : 0);

      // Group ends in sorted order: each pair once means the later
      // neighbours of i's own group plus every neighbour in later groups.
      const unsigned int       n_groups = cells.n_groups();
      std::vector<std::size_t> group_end(n_groups);
      for (unsigned int g = 0; g < n_groups; ++g)
        group_end[g] = cells.group_range(g).second;

#pragma omp parallel num_threads(n_team) if (n_team > 1)
      {
        double *const q =
          thread_sums.data() + std::size_t(omp_get_thread_num()) * block;
        std::fill(q, q + block, 0.);
        double *const                            q_wall  = q + n;
        double *const                            moments = q + 2 * n;
        std::vector<CoupledWallPair<dim>> *const pairs =
          collect ? &thread_pairs[omp_get_thread_num()] : nullptr;
        int lowest_coupled_group = static_cast<int>(n_groups);
        int highest_fluid_group  = -1;
        // Adds the gradient moments of pair (i, j) to particle a, with
        // c = V_other F: b += c (T_j - T_i) r_ij and M -= c r_ij (x) r_ij
        // hold from both sides, since r_ji (x) r_ji = r_ij (x) r_ij and
        // (T_i - T_j) r_ji = (T_j - T_i) r_ij.
        const auto add_moments = [&](const std::size_t a,
                                     const double      c,
                                     const double      dT,
                                     const Vec<dim>   &r_ij) {
          double *m = moments + a * n_moments;
          for (int d = 0; d < dim; ++d)
            m[d] += c * dT * r_ij[d];
          int k = dim;
          for (int d = 0; d < dim; ++d)
            for (int e = d; e < dim; ++e)
              m[k++] -= c * r_ij[d] * r_ij[e];
        };

        // Chunks dealt to the threads in turn (OpenMP's static schedule
        // with a chunk size: chunk c to thread c mod team, each thread's in
        // increasing order): the melt comes first in the cell order and the
        // coupled walls, which cost nothing here, after it, so two halves
        // gave one thread all the melt. A static schedule keeps each
        // thread's pairs, and so the sums, the same from run to run for a
        // given thread count.
#pragma omp for schedule(static, chunk)
        for (std::size_t k = 0; k < n; ++k)
          {
            if (collect && k % chunk == 0)
              chunk_begin[k / chunk] = pairs->size();
            const std::size_t i      = sorted[k];
            const ThermalRole role_i = role[i];
            if (role_i == ThermalRole::adiabatic)
              continue;
            unsigned int g = 0;
            while (k >= group_end[g])
              ++g;
            if (role_i == ThermalRole::coupled_wall)
              {
                // The hand-over is complete only if fluid scans every
                // coupled wall: these must lie in a later group.
                lowest_coupled_group =
                  std::min(lowest_coupled_group, static_cast<int>(g));
                continue;
              }
            if (collect && particles.kind[i] == ParticleKind::fluid)
              highest_fluid_group =
                std::max(highest_fluid_group, static_cast<int>(g));
            const bool   active_i = role_i == ThermalRole::active;
            const double V_i      = volume[i];
            const double T_i      = T[i];
            const bool   grad_i   = any_gradient && want_gradient[i];
            // Fluid melt (group 0) meets every coupled wall near it in this
            // scan; frozen melt shares the walls' group and sees only the
            // later ones, so the coupling scans for those itself.
            const bool collect_i =
              collect && particles.kind[i] == ParticleKind::fluid;
            double q_i = 0., q_wall_i = 0.;

            const auto pair = [&](const std::size_t j,
                                  const Vec<dim>   &r_ij,
                                  const double      r) {
              const ThermalRole role_j   = role[j];
              const bool        active_j = role_j == ThermalRole::active;
              if (role_j == ThermalRole::coupled_wall)
                {
                  if (collect_i)
                    pairs->push_back({static_cast<std::uint32_t>(i),
                                      static_cast<std::uint32_t>(j),
                                      r_ij,
                                      r});
                  return;
                }
              if (role_j == ThermalRole::adiabatic || (!active_i && !active_j))
                return;
              const double F = w.gradient_factor(r);
              if (any_gradient)
                {
                  const double dT = T[j] - T_i;
                  if (grad_i)
                    add_moments(i, volume[j] * F, dT, r_ij);
                  if (want_gradient[j])
                    add_moments(j, V_i * F, dT, r_ij);
                }
              if (active_i && active_j)
                {
                  const double Q =
                    mat[j] == mat[i] ?
                      pair_heat_rate_kirchhoff(V_i,
                                               volume[j],
                                               kirchhoff[i],
                                               kirchhoff[j],
                                               r,
                                               F,
                                               eta2) :
                      pair_heat_rate(V_i,
                                     volume[j],
                                     pair_conductance_cleary1999(
                                       conductivity[i], conductivity[j]),
                                     T_i,
                                     T[j],
                                     r,
                                     F,
                                     eta2);
                  q_i += Q;
                  q[j] -= Q;
                }
              else if (active_i && role_j == ThermalRole::fixed_wall)
                {
                  const double Q =
                    pair_heat_rate(V_i,
                                   volume[j],
                                   fixed_wall_conductance(conductivity[i]),
                                   T_i,
                                   T[j],
                                   r,
                                   F,
                                   eta2);
                  q_i += Q;
                  q_wall_i -= Q;
                }
              else if (active_j && role_i == ThermalRole::fixed_wall)
                {
                  // Seen from j: r_ji = -r_ij has the same length, so Q is
                  // the one a gather from j computes.
                  const double Q =
                    pair_heat_rate(volume[j],
                                   V_i,
                                   fixed_wall_conductance(conductivity[j]),
                                   T[j],
                                   T_i,
                                   r,
                                   F,
                                   eta2);
                  q[j] += Q;
                  q_wall[j] -= Q;
                }
              // htc pairs: gathered below.
            };
            cells.for_each_later_neighbour(k, x, radius, pair);
            for (unsigned int g2 = g + 1; g2 < n_groups; ++g2)
              cells.for_each_neighbour_in_group(i, g2, x, radius, pair);
            q[i] += q_i;
            q_wall[i] += q_wall_i;
          }

        if (collect)
          {
            thread_groups[2 * omp_get_thread_num()]     = lowest_coupled_group;
            thread_groups[2 * omp_get_thread_num() + 1] = highest_fluid_group;
          }

          // Sum the threads' accumulators in thread order (reproducible).
#pragma omp for schedule(static)
        for (std::size_t i = 0; i < n; ++i)
          {
            double qi = 0., qwi = 0.;
            for (unsigned int t = 0; t < n_team; ++t)
              {
                qi += thread_sums[t * block + i];
                qwi += thread_sums[t * block + n + i];
              }
            heat_rate[i]      = role[i] == ThermalRole::active ? qi : 0.;
            wall_heat_rate[i] = qwi;
            if (any_gradient && want_gradient[i])
              {
                std::array<double, n_moments> m{};
                for (unsigned int t = 0; t < n_team; ++t)
                  for (std::size_t c = 0; c < n_moments; ++c)
                    m[c] += thread_sums[t * block + 2 * n + i * n_moments + c];
                Vec<dim>                                 b;
                std::array<std::array<double, dim>, dim> M{};
                for (int d = 0; d < dim; ++d)
                  b[d] = m[d];
                int c = dim;
                for (int d = 0; d < dim; ++d)
                  for (int e = d; e < dim; ++e)
                    M[d][e] = M[e][d] = m[c++];
                gradient[i] = solve_symmetric<dim>(M, b);
              }
          }
      }

      if (collect)
        {
          int lowest = static_cast<int>(n_groups), highest = -1;
          for (unsigned int t = 0; t < n_team; ++t)
            {
              lowest  = std::min(lowest, thread_groups[2 * t]);
              highest = std::max(highest, thread_groups[2 * t + 1]);
            }
          if (lowest <= highest)
            throw std::logic_error(
              "heat conduction: coupled walls must lie in a later cell-list "
              "group than the fluid (the simulation's grouping) for their "
              "pairs to be handed over");
          for (std::size_t c = 0; c < n_chunks; ++c)
            {
              const auto       &list  = thread_pairs[c % n_team];
              const std::size_t begin = chunk_begin[c],
                                end   = c + n_team < n_chunks ?
                                          chunk_begin[c + n_team] :
                                          list.size();
              coupled_pairs->insert(coupled_pairs->end(),
                                    list.begin() + begin,
                                    list.begin() + end);
            }
        }
      if (!any_htc)
        return;
      // Heat-transfer-coefficient walls: the wall normal at i is the
      // direction of sum_j V_j grad_i W_ij over i's htc neighbours, so
      // these pairs are gathered from the active side once it is known.
      std::vector<WallPair<dim>> htc_pairs;
      for (std::size_t i = 0; i < n; ++i)
        {
          if (role[i] != ThermalRole::active)
            continue;
          Vec<dim> normal;
          htc_pairs.clear();
          cells.for_each_neighbour(i,
                                   x,
                                   radius,
                                   [&](const std::size_t j,
                                       const Vec<dim>   &r_ij,
                                       const double      r) {
                                     if (role[j] != ThermalRole::htc_wall)
                                       return;
                                     const double F = w.gradient_factor(r);
                                     normal += (volume[j] * F) * r_ij;
                                     htc_pairs.push_back({j, r_ij, r, F});
                                   });
          if (htc_pairs.empty())
            continue;
          const double nn = norm(normal);
          if (nn > 0.)
            normal *= 1. / nn;
          for (const auto &pair : htc_pairs)
            {
              const std::size_t j   = pair.j;
              const double      d_n = std::abs(dot(pair.r_ij, normal));
              const double      Q =
                pair_heat_rate(volume[i],
                               volume[j],
                               series_pair_conductance(
                                 conductivity[i], inf, wall_htc[mat[j]], d_n),
                               T[i],
                               T[j],
                               pair.r,
                               pair.F,
                               eta2);
              heat_rate[i] += Q;
              wall_heat_rate[i] -= Q;
            }
        }
    }



    template <int dim>
    void
    HeatConductionCleary1999<dim>::conductance_graph(
      const Particles<dim>           &particles,
      const CellList<dim>            &cells,
      const std::vector<ThermalRole> &role,
      const std::vector<double>      &conductivity,
      const std::vector<double>      &wall_htc,
      ConductanceGraph               &graph) const
    {
      const auto with_kernel = [&](const auto &w) {
        const std::size_t n      = particles.n_particles();
        const double      radius = w.support_radius();
        const double      eta2   = 0.01 * h * h;
        constexpr double  inf    = std::numeric_limits<double>::infinity();
        const auto       &x      = particles.position;
        const auto       &mat    = particles.material;
        graph.row_start.assign(n + 1, 0);
        graph.column.clear();
        graph.value.clear();
        graph.diagonal.assign(n, 0.);
        for (std::size_t i = 0; i < n; ++i)
          {
            graph.row_start[i] = graph.column.size();
            if (role[i] != ThermalRole::active)
              continue;
            const double V_i = particles.mass[i] / particles.density[i];
            const double k_i = conductivity[i];
            double       d   = 0.;
            cells.for_each_neighbour(
              i,
              x,
              radius,
              [&](const std::size_t j, const Vec<dim> &, const double r) {
                const ThermalRole role_j = role[j];
                if (role_j == ThermalRole::adiabatic ||
                    role_j == ThermalRole::coupled_wall || r == 0.)
                  return;
                const double V_j = particles.mass[j] / particles.density[j];
                const double r2  = r * r;
                const double wij =
                  -(V_i * V_j) * w.gradient_factor(r) * r2 / (r2 + eta2);
                if (role_j == ThermalRole::active)
                  {
                    if (mat[j] == mat[i])
                      {
                        d += 2. * wij * k_i;
                        graph.column.push_back(static_cast<std::uint32_t>(j));
                        graph.value.push_back(-2. * wij * conductivity[j]);
                      }
                    else
                      {
                        const double K =
                          pair_conductance_cleary1999(k_i, conductivity[j]);
                        d += wij * K;
                        graph.column.push_back(static_cast<std::uint32_t>(j));
                        graph.value.push_back(-wij * K);
                      }
                  }
                else if (role_j == ThermalRole::fixed_wall)
                  d += wij * series_pair_conductance(k_i, inf, inf, 0.);
                else if (role_j == ThermalRole::htc_wall)
                  d += wij *
                       series_pair_conductance(k_i, inf, wall_htc[mat[j]], r);
              });
            graph.diagonal[i] = d;
          }
        graph.row_start[n] = graph.column.size();
      };
      if (kernel == ThermalKernel::cubic_spline_monaghan1992)
        with_kernel(CubicSplineKernel<dim>(h));
      else
        with_kernel(WendlandC2Kernel<dim>(h));
    }



    template class HeatConductionCleary1999<2>;
    template class HeatConductionCleary1999<3>;
  } // namespace sph
} // namespace sphcast
