#ifndef sphcast_sph_heat_conduction_cleary1999_h
#define sphcast_sph_heat_conduction_cleary1999_h

#include <cmath>
#include <cstdint>
#include <limits>
#include <sphcast/sph/heat/heat_settings.h>
#include <sphcast/sph/neighbour_search.h>
#include <sphcast/sph/particles.h>
#include <sphcast/sph/vec.h>
#include <vector>

namespace sphcast
{
  namespace sph
  {
    /**
     * Pair conductance of seed eq. (24) (Cleary & Monaghan 1999),
     * `K_ij = 4 k_i k_j/(k_i + k_j)` [W/(m K)]: twice the harmonic mean,
     * which keeps the flux continuous across a jump in conductivity. Zero
     * when either conductivity is zero. Symmetric to the last bit.
     */
    inline double
    pair_conductance_cleary1999(const double k_i, const double k_j)
    {
      const double sum = k_i + k_j;
      return sum > 0. ? 4. * k_i * k_j / sum : 0.;
    }

    /**
     * Pair conductance with the two half-paths and an interfacial
     * resistance in series [W/(m K)]:
     * `K_ij = 2 / (1/(2 k_i) + 1/(2 k_j) + 1/(h d_n))`.
     *
     * Why this form: eq. (24) treats a pair at distance d as a 1D bar whose
     * halves conduct with k_i and k_j; its conductance per area is
     * `K_ij/(2d)` (and `K_ij = 4 k_i k_j/(k_i+k_j)` for h = inf). An
     * interface between the two adds the resistance 1/h per area. Across a
     * plane interface the pairs span it at the normal distance d_n, so the
     * series resistance uses d_n: then the total flux of the SPH sum is
     * exactly h (T_1 - T_2) when the resistance dominates (the lattice
     * moment `sum V_j x_ij^2 (-F r^2/(r^2+eta^2)) = 1` of the conduction
     * operator), and the harmonic eq. (24) when it does not.
     *
     * @p k_j = +inf: partner held at its temperature (a thermal wall at T_w,
     * or a mould surface point in the coupling); then K = 4 k_i for perfect
     * contact, the value that gives the exact boundary flux for a linear
     * temperature profile. @p htc = +inf: perfect contact. @p d_n [m] >= 0.
     */
    inline double
    series_pair_conductance(const double k_i,
                            const double k_j,
                            const double htc,
                            const double d_n)
    {
      if (!(k_i > 0.) || !(k_j > 0.))
        return 0.;
      double resistance = 0.5 / k_i;
      if (!std::isinf(k_j))
        resistance += 0.5 / k_j;
      if (!std::isinf(htc))
        {
          const double hd = htc * d_n;
          if (!(hd > 0.))
            return 0.;
          resistance += 1. / hd;
        }
      return 2. / resistance;
    }

    /**
     * Heat flowing into particle i from j per unit time [W] (W/m in 2D),
     * seed eq. (24) multiplied by m_i:
     * `Q_ij = V_i V_j K_ij (T_i - T_j) F(r) r^2/(r^2 + eta^2)`,
     * with the volumes V = m/rho [m^dim], @p K_ij from
     * pair_conductance_cleary1999() or series_pair_conductance(), the
     * temperatures [K], @p r = |r_ij| [m], @p gradient_factor
     * `F = (grad_i W_ij)/r_ij` (negative) [1/m^(dim+2)] and @p eta2 = (0.1 h)^2
     * [m^2]. Q_ji = -Q_ij to the last bit, so the sum conserves energy to
     * round-off. This is the law the coupling uses between a melt particle
     * and a mould interface point.
     */
    inline double
    pair_heat_rate(const double V_i,
                   const double V_j,
                   const double K_ij,
                   const double T_i,
                   const double T_j,
                   const double r,
                   const double gradient_factor,
                   const double eta2)
    {
      const double r2 = r * r;
      return (V_i * V_j) * K_ij * (T_i - T_j) * (gradient_factor * r2) /
             (r2 + eta2);
    }

    /**
     * Heat into particle i from j of the same material with k(T) [W], in
     * the Kirchhoff form: eq. (24) applied to the Kirchhoff potential
     * `Phi(T) = int k dT` [W/m], `Q_ij = V_i V_j 2 (Phi_i - Phi_j) F r^2/
     * (r^2 + eta^2)`, because `div(k grad T) = lap Phi`.
     *
     * Why: with k evaluated at each particle's temperature, a pair that
     * spans a steep k(T) step (an alloy whose conductivity jumps on
     * freezing) changes its conductance when one side crosses the step, and
     * a particle next to a freezing one can warm by several kelvin (11 K for
     * A356 properties over a 1 K range at dp = 1.25 mm). In the Kirchhoff
     * form the pair flux depends on the two temperatures only, and is
     * monotone in each, so the discrete maximum principle holds. For
     * constant k it is eq. (24) exactly. Arguments as pair_heat_rate(),
     * with @p Phi_i, @p Phi_j [W/m].
     */
    inline double
    pair_heat_rate_kirchhoff(const double V_i,
                             const double V_j,
                             const double Phi_i,
                             const double Phi_j,
                             const double r,
                             const double gradient_factor,
                             const double eta2)
    {
      const double r2 = r * r;
      return (V_i * V_j) * (2. * (Phi_i - Phi_j)) * (gradient_factor * r2) /
             (r2 + eta2);
    }

    /// What a particle is in the thermal problem.
    enum class ThermalRole : std::uint8_t
    {
      /// Carries enthalpy that evolves (melt, frozen melt, conducting wall).
      active,
      /// Wall held at its temperature, perfect contact.
      fixed_wall,
      /// Wall at its temperature behind a heat-transfer coefficient.
      htc_wall,
      /// Takes no part in conduction.
      adiabatic,
      /// A wall whose exchange with the melt is evaluated elsewhere (the
      /// melt-mould coupling): no heat here, its melt pairs handed over.
      coupled_wall
    };

    /**
     * A pair of a fluid melt particle and a coupled wall particle within
     * the kernel support, as the conduction pass found it: the coupling
     * evaluates its heat from these, without a neighbour scan of its own.
     */
    template <int dim>
    struct CoupledWallPair
    {
      /// Index of the melt particle.
      std::uint32_t melt;
      /// Index of the wall particle.
      std::uint32_t wall;
      /// x_melt - x_wall [m].
      Vec<dim> r;
      /// |r| [m].
      double distance;
    };

    /**
     * The derivative of the conduction operator with the conductivities
     * held, `A_ij = -dQ_i/dT_j` [W/K] (W/(m K) in 2D), over the active
     * particles, in compressed rows (HeatConductionCleary1999::
     * conductance_graph()). The Jacobian of an implicit step.
     */
    struct ConductanceGraph
    {
      /// Row i's entries are [row_start[i], row_start[i + 1]).
      std::vector<std::size_t> row_start;
      /// Column (particle index) of each off-diagonal entry.
      std::vector<std::uint32_t> column;
      /// -dQ_i/dT_j <= 0 of each off-diagonal entry [W/K].
      std::vector<double> value;
      /// -dQ_i/dT_i >= 0, wall partners included [W/K].
      std::vector<double> diagonal;
    };

    /**
     * The SPH conduction operator, seed eq. (24) (Cleary & Monaghan 1999),
     * over melt particles, conducting walls and thermal wall particles.
     *
     * For every active particle i it gathers
     * - active neighbours of the same material in the Kirchhoff form
     *   (pair_heat_rate_kirchhoff()), of another material with
     *   `K = 4 k_i k_j/(k_i+k_j)` (flux continuity across the jump);
     * - fixed-temperature wall neighbours as partners held at T_w
     *   (series_pair_conductance() with k_j = inf, h = inf: K = 4 k_i);
     * - heat-transfer-coefficient walls with the series law and d_n the
     *   distance along the local wall normal, estimated at i as the
     *   direction of `sum_j V_j grad_i W_ij` over those wall neighbours
     *   (exact for a plane wall, the bisector at a corner);
     * - adiabatic walls not at all;
     * - coupled walls not at all, but each pair of a fluid particle with
     *   one is appended to @p coupled_pairs, in the cell list's order (the
     *   same list for any thread count).
     * Each pair except the htc ones is evaluated once, from the particle
     * that comes first in the cell list's order (group by group, as the
     * flow loop), and adds +Q_ij to i and -Q_ij to j: half the kernel,
     * distance and conductance work of a gather from both sides. With
     * several threads each thread adds into its own accumulator, summed in
     * thread order, so results are bitwise reproducible for a given thread
     * count. The htc pairs are gathered from the melt side, because the
     * wall normal at i must be known before their first pair.
     *
     * Optionally the temperature gradient with the first-order kernel
     * correction `grad T_i = M_i^-1 sum_j V_j (T_j - T_i) grad_i W_ij`,
     * `M_i = sum_j V_j (x_j - x_i) (x) grad_i W_ij` (exact for linear T,
     * also next to a wall) for the casting outputs.
     */
    template <int dim>
    class HeatConductionCleary1999
    {
    public:
      /// Operator with smoothing length @p h [m] and @p kernel.
      HeatConductionCleary1999(double h, ThermalKernel kernel);

      /// Smoothing length h [m].
      double
      smoothing_length() const
      {
        return h;
      }

      /**
       * Threads of compute(); 0 (the default) for omp_get_max_threads().
       * Below 2048 particles per thread it uses fewer (one for a small
       * scene), because the fork and barrier of a parallel region cost more
       * than the pair loop there.
       */
      void
      set_n_threads(const unsigned int n)
      {
        n_threads = n;
      }

      /// Threads for a pass over @p n particles: those of set_n_threads(),
      /// fewer below 2048 particles per thread, at least one.
      unsigned int
      team_size(std::size_t n) const;

      /// Kernel support radius 2h [m]: the neighbour-search radius.
      double
      support_radius() const
      {
        return 2. * h;
      }

      /**
       * Evaluate the operator.
       *
       * @param particles    positions, masses, densities, temperatures
       * @param cells        cell list built on the positions, cell size
       *                     >= support_radius()
       * @param role         thermal role of every particle
       * @param conductivity k of every active particle [W/(m K)]
       * @param kirchhoff    Phi(T) = int k dT of every active particle
       *                     [W/m], for same-material pairs
       * @param wall_htc     h [W/(m^2 K)] of htc walls, by material index
       * @param want_gradient per particle: compute the gradient (may be
       *                     empty: none)
       * @param heat_rate    out: heat into each particle [W]; 0 for walls
       * @param wall_heat_rate out: heat from each active particle into
       *                     fixed and htc walls [W]
       * @param gradient     out: grad T where wanted [K/m]
       * @param coupled_pairs out (may be null when no role is
       *                     coupled_wall): the fluid-coupled wall pairs
       */
      void
      compute(const Particles<dim>              &particles,
              const CellList<dim>               &cells,
              const std::vector<ThermalRole>    &role,
              const std::vector<double>         &conductivity,
              const std::vector<double>         &kirchhoff,
              const std::vector<double>         &wall_htc,
              const std::vector<std::uint8_t>   &want_gradient,
              std::vector<double>               &heat_rate,
              std::vector<double>               &wall_heat_rate,
              std::vector<Vec<dim>>             &gradient,
              std::vector<CoupledWallPair<dim>> *coupled_pairs = nullptr) const;

      /**
       * The operator's derivative for an implicit step: @p graph gets
       * `-dQ_i/dT_j` of compute() with the conductivities held at
       * @p conductivity, for every active particle i: its active partners
       * (Kirchhoff pairs `2 w k_j`, pairs of two materials `w K_ij`, with
       * `w = -V_i V_j F r^2/(r^2 + eta^2)`) and, on the diagonal, its fixed
       * and htc walls (the htc pairs at d_n = r: an approximation, which
       * only slows Newton's convergence, not its root). Coupled walls are
       * not included (their module adds its own diagonal).
       */
      void
      conductance_graph(const Particles<dim>           &particles,
                        const CellList<dim>            &cells,
                        const std::vector<ThermalRole> &role,
                        const std::vector<double>      &conductivity,
                        const std::vector<double>      &wall_htc,
                        ConductanceGraph               &graph) const;

    private:
      double        h;
      ThermalKernel kernel;
      unsigned int  n_threads = 0;

      /// Per-thread pair sums of the last compute() (thread t owns a block
      /// of n (2 + moments) entries): scratch, not state, kept to avoid an
      /// allocation per step. compute() is therefore not reentrant on one
      /// object.
      mutable std::vector<double> thread_sums;
      /// V = m/rho of every particle [m^dim], scratch as thread_sums.
      mutable std::vector<double> volume;
      /// Per-thread coupled pairs, concatenated in thread order.
      mutable std::vector<std::vector<CoupledWallPair<dim>>> thread_pairs;

      template <class Kernel>
      void
      compute_with(const Kernel                      &w,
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
                   std::vector<CoupledWallPair<dim>> *coupled_pairs) const;
    };
  } // namespace sph
} // namespace sphcast

#endif
