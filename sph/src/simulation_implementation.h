/**
 * @file
 * The state and inner steps of Simulation<dim> (its Implementation), shared
 * by the files that hold them, one per physics: set-up and particle
 * generation, continuity, momentum, the wall models, inflow and outflow,
 * pistons, time integration, diagnostics and the state archive. Internal to
 * the library: not installed, not included by users of Simulation.
 */
#ifndef sphcast_sph_simulation_implementation_h
#define sphcast_sph_simulation_implementation_h

#include "flow_pair_terms.h"
#include "wall_adami2012.h"
#include "wall_monaghan1994.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <omp.h>
#include <sphcast/sph/flow/equation_of_state_tait.h>
#include <sphcast/sph/geometry/scene_geometry.h>
#include <sphcast/sph/indicators/free_surface_history.h>
#include <sphcast/sph/kernels/kernel_cubic_spline_monaghan1992.h>
#include <sphcast/sph/kernels/kernel_wendland1995.h>
#include <sphcast/sph/probes/probe_set.h>
#include <sphcast/sph/simulation.h>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace sphcast
{
  namespace sph
  {
    namespace internal
    {
      constexpr double nan = std::numeric_limits<double>::quiet_NaN();
      constexpr double inf = std::numeric_limits<double>::infinity();

      /// Particles that bound the fluid: walls, frozen melt, inlet buffer.
      inline bool
      is_boundary(const ParticleKind k)
      {
        return k != ParticleKind::fluid;
      }

      template <int dim>
      Vec<dim>
      unit(const Vec<dim> &v)
      {
        const double n = norm(v);
        return n > 0. ? (1. / n) * v : v;
      }

      template <int dim>
      std::size_t
      n_fluid_of(const Particles<dim> &p)
      {
        return static_cast<std::size_t>(
          std::count(p.kind.begin(), p.kind.end(), ParticleKind::fluid));
      }

      /// Two unit vectors orthogonal to n (3D) or one (2D).
      template <int dim>
      std::array<Vec<dim>, dim - 1>
      tangents(const Vec<dim> &n)
      {
        std::array<Vec<dim>, dim - 1> t;
        if constexpr (dim == 2)
          t[0] = Vec<2>{{-n[1], n[0]}};
        else
          {
            Vec<3> a  = std::abs(n[0]) < 0.9 ? Vec<3>{{1., 0., 0.}} :
                                               Vec<3>{{0., 1., 0.}};
            Vec<3> t0 = unit<3>(a - dot(a, n) * n);
            t[0]      = t0;
            t[1]      = Vec<3>{{n[1] * t0[2] - n[2] * t0[1],
                                n[2] * t0[0] - n[0] * t0[2],
                                n[0] * t0[1] - n[1] * t0[0]}};
          }
        return t;
      }

      /**
       * The flow's pair kernel at the fixed h: W(r) whatever the pair, the
       * kernel itself once inlined (what every scene without
       * SceneSettings::variable_smoothing_length runs).
       */
      template <class Kernel>
      struct FixedPairKernel
      {
        const Kernel &W;

        double
        value(const double r, std::size_t, std::size_t) const
        {
          return W.value(r);
        }

        double
        gradient_factor(const double r, std::size_t, std::size_t) const
        {
          return W.gradient_factor(r);
        }

        /// The kernel at h0.
        const Kernel &
        nominal() const
        {
          return W;
        }
      };

      /**
       * The pair kernel of seed eq. 20: W(r, h_ij), h_ij = (h_i + h_j)/2
       * from the per-particle smoothing lengths @p h [m], symmetric in i
       * and j as the pair loops need.
       */
      template <class Kernel>
      struct VariablePairKernel
      {
        const Kernel &W;
        const double *h;

        double
        value(const double r, const std::size_t i, const std::size_t j) const
        {
          return Kernel(0.5 * (h[i] + h[j])).value(r);
        }

        double
        gradient_factor(const double      r,
                        const std::size_t i,
                        const std::size_t j) const
        {
          return Kernel(0.5 * (h[i] + h[j])).gradient_factor(r);
        }

        const Kernel &
        nominal() const
        {
          return W;
        }
      };
    } // namespace internal

    template <int dim>
    class Simulation<dim>::Implementation
    {
    public:
      Implementation(const SceneSettings &settings);

      SceneSettings  s;
      Particles<dim> p;
      CellList<dim>  cells;
      bool           cells_valid = false;

      double dp, h, support, c0, xi, eta2, V0;
      // Variable smoothing length (seed eq. 20): h per particle in the
      // current order, the smallest of the fluid's, and the cap that keeps
      // the support inside the wall layers [m]; support is then 2 max h_i
      // and support0 = 2 h0 the nominal support.
      std::vector<double> h_of;
      double              h_min = 0., h_cap = 0., support0 = 0.;
      Vec<dim>            g;
      unsigned            n_threads;

      std::vector<TaitEquationOfState> eos;
      std::vector<double>              mu;

      std::unique_ptr<SceneGeometry<dim>> geometry;
      Vec<dim>                            domain_lo, domain_hi;

      // Velocity a boundary particle shows to the viscous term (Adami
      // no-slip: 2 v_w - extrapolated fluid velocity) [m/s].
      std::vector<Vec<dim>> wall_viscous_velocity;
      // Piston index + 1 of each particle; empty without pistons.
      std::vector<std::uint8_t> piston_of;
      // Inlet index + 1 of each inlet-buffer particle; empty without inlets.
      std::vector<std::uint8_t> inlet_of;

      struct InletState
      {
        Vec<dim>              centre, n;
        std::vector<Vec<dim>> cross_section;
        double                area     = 0.;
        double                s_last   = 0.; // position of the newest layer
        unsigned int          material = 0;
      };
      std::vector<InletState> inlets;
      unsigned int            n_layers;

      std::vector<std::shared_ptr<PhysicsModule<dim>>> modules;

      double        time          = 0.;
      unsigned long steps         = 0;
      double        last_dt       = 0.;
      double        mass_injected = 0., mass_removed = 0.;
      std::size_t   n_leaked     = 0;
      std::size_t   interactions = 0;
      /// Energy held by the wall contact force at the last momentum pass [J].
      double wall_contact_energy = 0.;
      /// First time each point probe was wet [s]; NaN: not yet.
      std::vector<double> arrival;
      /// The scene's instruments (evaluated only when asked, but for the
      /// point probes' arrival, checked every step until it is reached).
      std::unique_ptr<ProbeSet<dim>> probe_set;
      std::size_t                    fill_capacity = 0;
      // The fill region's lattice: first index and extent per direction,
      // and which of its sites lie in the fluid space (1) or not (0), in
      // x-fastest order. Diagnostics marks the sites melt covers on it.
      std::array<long long, dim> fill_first{}, fill_extent{};
      std::vector<std::uint8_t>  fill_site;
      Vec<dim>                   lattice_origin;
      /// First time melt covered each site of the fill region [s] (NaN:
      /// not yet), in fill_site's order; empty until the first record.
      std::vector<double> fill_site_time;
      /// The free surface's history (exposure, front meetings), kept where
      /// the scene has a fill region; sampled while the melt flows, each
      /// time it may have moved half a spacing (step()).
      std::unique_ptr<FreeSurfaceHistory<dim>> surface_history;
      /// Largest distance the melt may have moved since the last sample
      /// [m] (state: it decides when the next sample falls).
      double motion_since_surface_sample = 0.;
      /// Largest melt or inlet speed of the last flow step [m/s].
      double last_max_speed = 0.;

      /// Which sites of the fill region melt covers now (1), in
      /// fill_site's order (covered_fill_fraction()).
      std::vector<std::uint8_t>
      covered_sites() const;

      // Scratch of the rate loops, refreshed every evaluation (not state):
      // 1/rho and P/rho^2 of every particle, so that a pair costs no
      // division for them.
      std::vector<double> inverse_density;
      std::vector<double> pressure_over_density2;
      // Per-thread accumulators of the symmetric pair loops (thread t owns
      // entries [t n, (t+1) n)); empty with one thread, which adds into the
      // particle arrays directly.
      std::vector<double>   thread_density_rates;
      std::vector<Vec<dim>> thread_accelerations;
      // Per cell of the current cell list: whether fluid lies in it or next
      // to it (CellList::mark_cells_near_group()), for the boundary pass.
      std::vector<std::uint8_t> cells_near_fluid;
      /// What the leak check knows of fluid particle i since its last
      /// distance evaluation: the particle (by id), where it was, and how
      /// far it could move from there and still not be leaked [m].
      struct LeakClearance
      {
        std::uint64_t id        = std::numeric_limits<std::uint64_t>::max();
        Vec<dim>      position  = Vec<dim>();
        double        clearance = -internal::inf;
      };
      std::vector<LeakClearance> leak_clearance;

      StepContext<dim>
      context()
      {
        return StepContext<dim>{
          p, cells, s, h, support, dp, time, last_dt, steps};
      }

      // ---- set-up (simulation_setup.cc, particle_generation.cc,
      //      inflow_outflow.cc, diagnostics.cc)
      void
      build_particles(const std::string &file);
      /// Lattice index range [first, last] per direction that covers the
      /// geometry and its wall layers; checks the particle count and the
      /// periodic extents, and sets the cell list's periodicity.
      std::pair<std::array<long long, dim>, std::array<long long, dim>>
      lattice_range(const std::string &file);
      /// Walls, pistons and fluid on the lattice sites of @p first to
      /// @p last.
      void
      fill_lattice(const std::string                &file,
                   const std::array<long long, dim> &first,
                   const std::array<long long, dim> &last);
      /// Per fluid block, the smallest of x.g/|g| over its corners [m]:
      /// the top from which the hydrostatic initial density is measured.
      std::vector<double>
      fluid_block_tops() const;
      void
      build_inlets(const std::string &file);
      /// Whether @p x lies in an inlet's buffer, which the walls leave
      /// open.
      bool
      in_inlet_buffer(const Vec<dim> &x) const;
      /// The n_layers buffer layers of every inlet at the start.
      void
      add_initial_inlet_layers();
      void
      add_inlet_layer(const std::size_t k, const double s_layer);
      /// Domain of the leak check (see Simulation::domain()).
      void
      set_leak_domain();
      /// Lattice sites of the fill region and its capacity.
      void
      build_fill_sites(const std::string &file);

      // ---- stepping
      /// Whether continuity and momentum run in the step starting now: a
      /// function of the time alone, so a restart needs no extra state.
      bool
      flow_active() const
      {
        return s.flow_active_at(time);
      }
      double
      stable_time_step();
      /// First half kick of the fluid and drift of fluid and inlet buffer.
      void
      kick_and_drift(double dt);
      /// Pistons move at their table's speed at mid-step.
      void
      move_pistons(double dt);
      /// Periodic directions: wrap the positions into the period.
      void
      wrap_periodic();
      /// Past Flow/End time: drop what motion the melt has left.
      void
      bring_to_rest();
      /// Second half kick of the fluid.
      void
      final_kick(double dt);
      /// Acceleration of boundary particle @p w that its wall imposes
      /// (pistons, inlet buffers) [m/s^2]; zero for static walls.
      Vec<dim>
      wall_acceleration(std::size_t w) const;
      void
      build_cells();
      void
      evaluate_accelerations();
      /// Call @p f with the scene's pair kernel: the kernel type of
      /// SceneSettings::kernel, at h0 or per pair (seed eq. 20).
      template <class F>
      void
      for_pair_kernel(const F &f)
      {
        auto with = [&](const auto &W) {
          using K = std::decay_t<decltype(W)>;
          if (s.variable_smoothing_length)
            f(internal::VariablePairKernel<K>{W, h_of.data()});
          else
            f(internal::FixedPairKernel<K>{W});
        };
        if (s.kernel == KernelType::cubic_spline)
          with(CubicSplineKernel<dim>(h));
        else
          with(WendlandC2Kernel<dim>(h));
      }
      /**
       * Call @p f with the scene's wall model (SceneSettings::boundary),
       * a set of inlined hooks that the boundary, continuity and momentum
       * passes call in their pair loops:
       *  - `extrapolates`: whether the boundary particles take their state
       *    from their fluid neighbours, through
       *    `extrapolate(w, eos, g - a_w, sum W, sum P W, sum rho r W,
       *    sum v W)`; otherwise they rest at rho0 and zero pressure;
       *  - `in_continuity`: whether the walls enter the continuity
       *    equation, through `continuity(v_i, j, r, F)` (times rho0 V0);
       *  - `add(i, j, r, rn, r^2, F, a, energy)`: the fluid-wall pair's
       *    acceleration of fluid particle i.
       * WallAdami2012 (wall_adami2012.h) and WallMonaghan1994
       * (wall_monaghan1994.h) are the models; a new one is a new header
       * with these hooks and a case here, and the passes stay as they
       * are. The momentum hook reads pressure_over_density2: the momentum
       * pass fills it before it asks for the model.
       */
      template <class F>
      void
      for_wall_model(const F &f)
      {
        const internal::NoSlipWallViscosity<dim> viscosity(
          s.slip == SlipCondition::no_slip,
          s.viscosity,
          ViscosityCleary1998<dim>(xi, eta2),
          ViscosityMorris1997<dim>(eta2));
        // Monaghan's repulsion strength, D = 0.1 c0^2
        // (wall_monaghan1994.h), for both models.
        const double D = 0.1 * c0 * c0;
        if (s.boundary == BoundaryModel::adami2012)
          f(internal::WallAdami2012<dim>{
            p.pressure.data(),
            p.density.data(),
            p.velocity.data(),
            wall_viscous_velocity.data(),
            p.kind.data(),
            pressure_over_density2.data(),
            s.wall_impact_pressure == WallImpactPressure::zhang2017,
            WallImpactPressureZhang2017<dim>(c0),
            RepulsionMonaghan1994<dim>(D,
                                       s.wall_contact_force ==
                                           WallContactForce::monaghan1994 ?
                                         0.75 * dp :
                                         0.),
            viscosity});
        else
          f(internal::WallMonaghan1994<dim>{RepulsionMonaghan1994<dim>(D, dp),
                                            p.velocity.data(),
                                            viscosity});
      }
      /// Pressure, density and no-slip velocity of the boundary particles
      /// (boundary_extrapolation.cc).
      void
      extrapolate_boundary();
      template <class Kernel, class Wall>
      void
      boundary_extrapolation(const Kernel &W, const Wall &wall);
      template <class Kernel>
      void
      continuity_rates(const Kernel &W);
      template <bool diffuse, class Kernel, class Diffusion, class Wall>
      void
      continuity_pass(const Kernel    &W,
                      const Diffusion &diffusion,
                      const Wall      &wall);
      template <class Kernel>
      void
      momentum_rates(const Kernel &W);
      template <class Kernel, class Wall>
      void
      momentum_pass(const Kernel &W, const Wall &wall);
      void
      update_density(double dt);
      /// Shepard reinitialisation and interior summation when due
      /// (density_reinitialisation.cc).
      void
      shepard_pass();
      void
      interior_summation_pass();
      template <class Kernel>
      void
      shepard(const Kernel &W);
      template <class Kernel>
      void
      interior_summation(const Kernel &W);
      void
      update_probes();
      /// Classify the melt's particles against the free surface and hand
      /// the sample to surface_history (free_surface_sampling.cc).
      void
      sample_free_surface();
      template <class Kernel>
      void
      sample_free_surface(const Kernel &W);
      /// Refuse wall sensors off a wall or facing into it, and gauges
      /// that start or end inside a wall (InputError).
      void
      check_probes(const std::string &file) const;
      void
      renumber(const std::vector<std::uint32_t> &old_of_new);
      void
      inflow_outflow(double dt);
      void
      check_leaks();
      double
      covered_fill_fraction() const;
      double
      inlet_speed(std::size_t k, double t) const;
    };
  } // namespace sph
} // namespace sphcast

#endif
