#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <type_traits>
#include <omp.h>
#include <sphcast/common/input_error.h>
#include <sphcast/common/section_timer.h>
#include <sphcast/sph/density_diffusion_fourtakas2019.h>
#include <sphcast/sph/density_diffusion_molteni2009.h>
#include <sphcast/sph/equation_of_state_tait.h>
#include <sphcast/sph/kernel_cubic_spline_monaghan1992.h>
#include <sphcast/sph/kernel_wendland1995.h>
#include <sphcast/sph/scene_geometry.h>
#include <sphcast/sph/simulation.h>
#include <sphcast/sph/state_io.h>
#include <sphcast/sph/time_table.h>
#include <sphcast/sph/viscosity_cleary1998.h>
#include <sphcast/sph/viscosity_morris1997.h>
#include <stdexcept>

namespace sphcast
{
  namespace sph
  {
// The pair lambdas are the hot loop; GCC otherwise keeps the larger ones
// out of line (a call per pair).
#if defined(__GNUC__)
#  define SPHCAST_ALWAYS_INLINE __attribute__((always_inline))
#else
#  define SPHCAST_ALWAYS_INLINE
#endif

    namespace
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
    } // namespace

    template <int dim>
    class Simulation<dim>::Implementation
    {
    public:
      Implementation(const SceneSettings &settings);

      SceneSettings  s;
      Particles<dim> p;
      CellList<dim>  cells;
      bool           cells_valid = false;

      double   dp, h, support, c0, xi, eta2, V0;
      // Variable smoothing length (seed eq. 20): h per particle in the
      // current order, the smallest of the fluid's, and the cap that keeps
      // the support inside the wall layers [m]; support is then 2 max h_i
      // and support0 = 2 h0 the nominal support.
      std::vector<double> h_of;
      double              h_min = 0., h_cap = 0., support0 = 0.;
      Vec<dim> g;
      unsigned n_threads;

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

      double              time          = 0.;
      unsigned long       steps         = 0;
      double              last_dt       = 0.;
      double              mass_injected = 0., mass_removed = 0.;
      std::size_t         n_leaked     = 0;
      std::size_t         interactions = 0;
      /// Energy held by the wall contact force at the last momentum pass [J].
      double              wall_contact_energy = 0.;
      std::vector<double> arrival;
      std::size_t         fill_capacity = 0;
      // The fill region's lattice: first index and extent per direction,
      // and which of its sites lie in the fluid space (1) or not (0), in
      // x-fastest order. Diagnostics marks the sites melt covers on it.
      std::array<long long, dim> fill_first{}, fill_extent{};
      std::vector<std::uint8_t>  fill_site;
      Vec<dim>                   lattice_origin;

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

      StepContext<dim>
      context()
      {
        return StepContext<dim>{
          p, cells, s, h, support, dp, time, last_dt, steps};
      }

      // ---- set-up
      void
      build_particles(const std::string &file);
      void
      add_inlet_layer(const std::size_t k, const double s_layer);

      // ---- stepping
      /// Whether continuity and momentum run in the step starting now: a
      /// function of the time alone, so a restart needs no extra state.
      bool
      flow_active() const
      {
        return s.flow_enabled &&
               (!(s.flow_end_time > 0.) || time < s.flow_end_time);
      }
      double
      stable_time_step();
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
            f(VariablePairKernel<K>{W, h_of.data()});
          else
            f(FixedPairKernel<K>{W});
        };
        if (s.kernel == KernelType::cubic_spline)
          with(CubicSplineKernel<dim>(h));
        else
          with(WendlandC2Kernel<dim>(h));
      }
      template <class Kernel>
      void
      boundary_extrapolation(const Kernel &W);
      template <class Kernel>
      void
      continuity_rates(const Kernel &W);
      template <bool diffuse, class Kernel, class Diffusion>
      void
      continuity_pass(const Kernel &W, const Diffusion &diffusion);
      template <class Kernel>
      void
      momentum_rates(const Kernel &W);
      void
      update_density(double dt);
      template <class Kernel>
      void
      shepard(const Kernel &W);
      template <class Kernel>
      void
      interior_summation(const Kernel &W);
      template <class Kernel>
      void
      update_probes(const Kernel &W);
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

    template <int dim>
    Simulation<dim>::Implementation::Implementation(
      const SceneSettings &settings)
      : s(settings)
    {
      const std::string file = "scene";
      if (s.dimension != dim)
        throw std::invalid_argument(
          "Simulation<dim>: settings.dimension differs");
      dp = s.particle_spacing;
      if (!(dp > 0.))
        throw InputError(file,
                         "Geometry/Particle spacing",
                         "must be > 0",
                         "(0, inf) m");
      h       = s.h_over_dp * dp;
      support = 2. * h;
      eta2    = 0.01 * h * h;
      V0      = std::pow(dp, dim);
      g       = to_vec<dim>(s.gravity);
      // Cleary's xi: the Taylor expansion's d + 2 under-predicts the
      // viscosity on a particle lattice. Measured with Poiseuille start-up
      // (cubic spline, h = 1.3 dp, docs/verification.md): 4.6 in 2D
      // (L2 error 0.66 % vs 15.7 % with 4), 5.6 in 3D (0.63 % vs 12.5 % with
      // 5).
      xi        = s.cleary_xi > 0. ? s.cleary_xi : (dim == 2 ? 4.6 : 5.6);
      n_threads = s.n_threads > 0 ? s.n_threads : omp_get_max_threads();
      n_layers  = s.n_wall_layers > 0 ?
                    s.n_wall_layers :
                    (s.boundary == BoundaryModel::monaghan1994 ?
                       1u :
                       static_cast<unsigned>(std::ceil(support / dp - 1e-9)));
      support0  = support;
      h_min     = h;
      // An Adami wall n_layers deep fills supports up to n_layers dp; a
      // melt particle in tension would otherwise reach past it (h grows
      // as rho falls). Monaghan walls are a force, not a support.
      h_cap = s.boundary == BoundaryModel::adami2012 ?
                std::max(h, 0.5 * n_layers * dp) :
                std::numeric_limits<double>::max();
      if (s.materials.empty())
        throw InputError(file,
                         "Melt/Density",
                         "no fluid material",
                         "one material");
      for (const auto &m : s.materials)
        {
          if (!(m.density > 0.))
            throw InputError(file,
                             "Melt/Density",
                             "must be > 0",
                             "(0, inf) kg/m^3");
          if (!(m.viscosity >= 0.))
            throw InputError(file,
                             "Melt/Viscosity",
                             "must be >= 0",
                             "[0, inf) Pa s");
        }

      geometry = std::make_unique<SceneGeometry<dim>>(s, file);

      // Sound speed: 10 x the fastest expected flow (weakly compressible:
      // density error ~ (v/c)^2 ~ 1%).
      c0 = s.sound_speed;
      if (!(c0 > 0.))
        {
          double       v_max = 0.;
          const double height =
            dot(geometry->upper() - geometry->lower(), unit<dim>(-1. * g));
          v_max = std::max(v_max, std::sqrt(2. * norm(g) * std::abs(height)));
          for (const auto &in : s.inlets)
            v_max = std::max(v_max, table_max_abs(in.speed_table));
          for (const auto &pi : s.pistons)
            v_max = std::max(v_max, table_max_abs(pi.speed_table));
          for (const auto &b : s.fluid_blocks)
            v_max = std::max(v_max, norm(to_vec<dim>(b.velocity)));
          if (!(v_max > 0.) && s.flow_enabled)
            throw InputError(file,
                             "Flow/Sound speed",
                             "cannot be derived: no gravity, inflow or motion",
                             "(0, inf) m/s");
          // A resting scene never evaluates the equation of state; any
          // positive c0 keeps it well defined.
          c0 = v_max > 0. ? 10. * v_max : 1.;
        }
      for (const auto &m : s.materials)
        {
          eos.emplace_back(m.density, c0, s.tait_gamma);
          mu.push_back(m.viscosity);
        }

      p.heat_enabled               = s.heat_enabled;
      p.solidification_enabled     = s.solidification_enabled;
      p.viscosity_of_new_particles = mu[0];
      build_particles(file);
      // Per-particle viscosity (solidification): the liquid value of each
      // particle's material until the heat module raises it.
      for (std::size_t i = 0; i < p.viscosity.size(); ++i)
        p.viscosity[i] = mu[p.material[i]];

      arrival.assign(s.probes.size(), nan);
      build_cells();
      if (s.flow_enabled)
        evaluate_accelerations();
    }

    template <int dim>
    void
    Simulation<dim>::Implementation::build_particles(const std::string &file)
    {
      const SceneGeometry<dim> &G    = *geometry;
      const double              wall = n_layers * dp;
      Vec<dim>                  lo = G.lower(), hi = G.upper();
      // Periodic directions hold no wall layers beyond the period.
      for (int d = 0; d < dim; ++d)
        if (!s.periodic[d])
          {
            lo[d] -= wall;
            hi[d] += wall;
          }
      // Lattice index range covering [lo, hi].
      std::array<long long, dim> i0, i1;
      double                     n_points = 1.;
      for (int d = 0; d < dim; ++d)
        {
          i0[d] = static_cast<long long>(
            std::floor((lo[d] - G.lattice_origin()[d]) / dp - 0.5));
          i1[d] = static_cast<long long>(
            std::ceil((hi[d] - G.lattice_origin()[d]) / dp - 0.5));
          n_points *= static_cast<double>(i1[d] - i0[d] + 1);
        }
      if (n_points > 4. * s.max_particles)
        throw InputError(file,
                         "Geometry/Particle spacing",
                         "the scene spans " + std::to_string(n_points) +
                           " lattice points at this spacing (limit " +
                           std::to_string(s.max_particles) +
                           " particles); check the spacing and surface scale",
                         "a spacing giving at most 'Maximum particles'");
      for (int d = 0; d < dim; ++d)
        if (s.periodic[d])
          {
            if (is_empty(s.domain, dim))
              throw InputError(file,
                               "Geometry/Periodic",
                               "periodic directions need a domain box",
                               "set Domain");
            const double L = s.domain.upper[d] - s.domain.lower[d];
            const double k = L / dp;
            if (std::abs(k - std::round(k)) > 1e-6 * k)
              throw InputError(
                file,
                "Geometry/Periodic",
                "the periodic extent " + std::to_string(L) +
                  " m is not a whole number of particle spacings",
                "domain extent = integer x Particle spacing");
            cells.set_periodicity(d, s.domain.lower[d], s.domain.upper[d]);
          }

      // Inlet cross-sections (lattice across the inlet) and wall exclusion.
      for (const auto &in : s.inlets)
        {
          InletState st;
          st.centre   = to_vec<dim>(in.centre);
          st.n        = unit<dim>(to_vec<dim>(in.direction));
          st.material = in.material;
          if (!(in.radius > 0.) || !(norm(to_vec<dim>(in.direction)) > 0.))
            throw InputError(file,
                             "Inflow/Inlets",
                             "inlet radius and direction must be non-zero",
                             "radius > 0");
          const auto t = tangents<dim>(st.n);
          const int  m = static_cast<int>(std::round(2. * in.radius / dp));
          if (m < 1)
            throw InputError(file,
                             "Inflow/Inlets",
                             "inlet narrower than one particle spacing",
                             "radius >= dp/2");
          if constexpr (dim == 2)
            for (int a = 0; a < m; ++a)
              st.cross_section.push_back(((a + 0.5) * dp - 0.5 * m * dp) *
                                         t[0]);
          else
            for (int a = 0; a < m; ++a)
              for (int b = 0; b < m; ++b)
                {
                  const double u = (a + 0.5) * dp - 0.5 * m * dp,
                               v = (b + 0.5) * dp - 0.5 * m * dp;
                  if (u * u + v * v < in.radius * in.radius)
                    st.cross_section.push_back(u * t[0] + v * t[1]);
                }
          st.area = st.cross_section.size() * std::pow(dp, dim - 1);
          inlets.push_back(st);
        }
      auto in_inlet_buffer = [&](const Vec<dim> &x) {
        for (std::size_t k = 0; k < inlets.size(); ++k)
          {
            const Vec<dim> r  = x - inlets[k].centre;
            const double   sn = dot(r, inlets[k].n);
            const double   rr = norm(r - sn * inlets[k].n);
            // The buffer's outermost sites lie dp/2 inside the inlet's
            // edge and the first wall column dp/2 outside it; a quarter
            // spacing keeps that column (a gap there lets melt escape
            // beside the buffer) and still clears sites off the lattice.
            if (sn > -(n_layers + 1.) * dp && sn < 0.5 * dp &&
                rr < s.inlets[k].radius + 0.25 * dp)
              return true;
          }
        return false;
      };

      const bool     any_piston = !s.pistons.empty();
      const Vec<dim> gdir       = unit<dim>(g);
      // Hydrostatic initial density per block (depth below the block top).
      std::vector<double> block_top(s.fluid_blocks.size(), inf);
      for (std::size_t b = 0; b < s.fluid_blocks.size(); ++b)
        {
          const Vec<dim> lo_b = to_vec<dim>(s.fluid_blocks[b].box.lower),
                         hi_b = to_vec<dim>(s.fluid_blocks[b].box.upper);
          double top          = inf;
          for (int c = 0; c < (1 << dim); ++c)
            {
              Vec<dim> corner;
              for (int d = 0; d < dim; ++d)
                corner[d] = (c >> d) & 1 ? hi_b[d] : lo_b[d];
              top = std::min(top, dot(corner, gdir));
            }
          block_top[b] = top;
        }

      std::array<long long, dim> idx = i0;
      for (;;)
        {
          Vec<dim> x;
          for (int d = 0; d < dim; ++d)
            x[d] = G.lattice_origin()[d] + (idx[d] + 0.5) * dp;
          bool inside_domain = true;
          for (int d = 0; d < dim; ++d)
            if (s.periodic[d] &&
                (x[d] < s.domain.lower[d] || x[d] >= s.domain.upper[d]))
              inside_domain = false;
          int piston = -1;
          for (std::size_t k = 0; k < s.pistons.size(); ++k)
            if (in_box<dim>(x, s.pistons[k].box))
              piston = static_cast<int>(k);
          if (inside_domain)
            {
              const double dist = G.distance(x);
              if (piston >= 0)
                {
                  p.add(x,
                        Vec<dim>(),
                        eos[0].reference_density(),
                        eos[0].reference_density() * V0,
                        ParticleKind::wall,
                        0);
                  if (any_piston)
                    piston_of.push_back(piston + 1);
                }
              else if (dist <= 0. && dist > -wall)
                {
                  if (!in_inlet_buffer(x))
                    {
                      p.add(x,
                            Vec<dim>(),
                            eos[0].reference_density(),
                            eos[0].reference_density() * V0,
                            ParticleKind::wall,
                            0);
                      if (any_piston)
                        piston_of.push_back(0);
                    }
                }
              else if (dist > 0.4 * dp)
                {
                  int block = -1;
                  for (std::size_t b = 0; b < s.fluid_blocks.size(); ++b)
                    if (in_box<dim>(x, s.fluid_blocks[b].box))
                      block = static_cast<int>(b);
                  const bool cavity = block < 0 && G.in_filled_cavity(x);
                  if (block >= 0 || cavity)
                    {
                      const unsigned mat =
                        block >= 0 ? s.fluid_blocks[block].material : 0;
                      if (mat >= eos.size())
                        throw InputError(file,
                                         "Geometry/Fluid boxes",
                                         "material index out of range",
                                         "0 .. number of materials - 1");
                      const double rho0  = eos[mat].reference_density();
                      double       depth = 0.;
                      // A resting (thermal-only) scene has no pressure
                      // field: keep rho0, which the conduction reads.
                      if (block >= 0 && norm(g) > 0. && s.flow_enabled)
                        depth = dot(x, gdir) - block_top[block];
                      const double rho =
                        eos[mat].density(rho0 * norm(g) * depth);
                      p.add(x,
                            block >= 0 ?
                              to_vec<dim>(s.fluid_blocks[block].velocity) :
                              Vec<dim>(),
                            rho,
                            rho0 * V0,
                            ParticleKind::fluid,
                            mat);
                      if (any_piston)
                        piston_of.push_back(0);
                      mass_injected += rho0 * V0;
                    }
                }
            }
          if (p.n_particles() > s.max_particles)
            throw InputError(file,
                             "Geometry/Particle spacing",
                             "more than " + std::to_string(s.max_particles) +
                               " particles",
                             "a coarser spacing or a smaller scale");
          int d = 0;
          for (; d < dim; ++d)
            {
              if (++idx[d] <= i1[d])
                break;
              idx[d] = i0[d];
            }
          if (d == dim)
            break;
        }
      if (!inlets.empty())
        inlet_of.assign(p.n_particles(), 0);
      for (std::size_t k = 0; k < inlets.size(); ++k)
        {
          for (unsigned l = 0; l < n_layers; ++l)
            add_inlet_layer(k, -(l + 0.5) * dp);
          // s_last follows the rearmost layer, from which the next one is
          // spaced. (It started at the front layer, -dp/2, which made the
          // first step emit n_layers - 1 layers on top of existing ones:
          // coincident pairs feel no force from each other, travelled as
          // double-mass particles and were driven into the floor, the
          // 'leaks' of FlowScene.InflowOutflowMassLedger.)
          inlets[k].s_last = -(n_layers - 0.5) * dp;
        }

      if (p.n_particles() == 0 || (n_fluid_of(p) == 0 && s.inlets.empty()))
        throw InputError(file,
                         "Geometry/Fluid boxes",
                         "the scene holds no fluid particle",
                         "fluid boxes inside the fluid space, or an inlet");

      // Domain for leak detection.
      if (!is_empty(s.domain, dim))
        {
          domain_lo = to_vec<dim>(s.domain.lower);
          domain_hi = to_vec<dim>(s.domain.upper);
        }
      else
        {
          domain_lo = G.lower();
          domain_hi = G.upper();
          for (int d = 0; d < dim; ++d)
            {
              const double m = 0.1 * (domain_hi[d] - domain_lo[d]) + wall;
              domain_lo[d] -= m;
              domain_hi[d] += m;
            }
        }

      // Fill region capacity: lattice points of the fluid space inside it.
      if (!is_empty(s.fill_region, dim))
        {
          std::array<long long, dim> f0, f1;
          for (int d = 0; d < dim; ++d)
            {
              f0[d] = static_cast<long long>(std::ceil(
                (s.fill_region.lower[d] - G.lattice_origin()[d]) / dp - 0.5));
              f1[d] = static_cast<long long>(std::floor(
                (s.fill_region.upper[d] - G.lattice_origin()[d]) / dp - 0.5));
              if (f1[d] < f0[d])
                throw InputError(file,
                                 "Probes/Fill region",
                                 "thinner than one particle spacing",
                                 "");
            }
          std::array<long long, dim> k = f0;
          for (int d = 0; d < dim; ++d)
            {
              fill_first[d]     = f0[d];
              fill_extent[d]    = f1[d] - f0[d] + 1;
              lattice_origin[d] = G.lattice_origin()[d];
            }
          for (;;)
            {
              Vec<dim> x;
              for (int d = 0; d < dim; ++d)
                x[d] = G.lattice_origin()[d] + (k[d] + 0.5) * dp;
              // The sites the initial fill would take (same lattice, same
              // first-wall-row exclusion).
              const bool site =
                G.distance(x) > 0.4 * dp && in_box<dim>(x, s.fill_region);
              fill_site.push_back(site);
              if (site)
                ++fill_capacity;
              int d = 0;
              for (; d < dim; ++d)
                {
                  if (++k[d] <= f1[d])
                    break;
                  k[d] = f0[d];
                }
              if (d == dim)
                break;
            }
        }
      wall_viscous_velocity.assign(p.n_particles(), Vec<dim>());
    }

    template <int dim>
    double
    Simulation<dim>::Implementation::inlet_speed(const std::size_t k,
                                                 const double      t) const
    {
      if (s.inlets[k].flow_rate > 0.)
        return s.inlets[k].flow_rate / inlets[k].area;
      return table_value(s.inlets[k].speed_table, t);
    }

    template <int dim>
    void
    Simulation<dim>::Implementation::add_inlet_layer(const std::size_t k,
                                                     const double      s_layer)
    {
      const InletState &st         = inlets[k];
      const double      rho0       = eos[st.material].reference_density();
      const Vec<dim>    v          = inlet_speed(k, time) * st.n;
      p.viscosity_of_new_particles = mu[st.material];
      for (const auto &c : st.cross_section)
        {
          p.add(st.centre + c + s_layer * st.n,
                v,
                rho0,
                rho0 * V0,
                ParticleKind::inlet,
                st.material);
          inlet_of.push_back(k + 1);
          if (!piston_of.empty())
            piston_of.push_back(0);
        }
    }

    template <int dim>
    void
    Simulation<dim>::Implementation::build_cells()
    {
      // Group 0 the fluid, group 1 everything that bounds it (see CellList):
      // the rate loops below rely on it, and build_cells() runs before every
      // flow evaluation, after the kinds of the step are known.
      const std::size_t n = p.n_particles();
      if (s.variable_smoothing_length)
        {
          // Seed eq. 20 from the current densities; the walls keep h0.
          h_of.assign(n, h);
          double h_max = h, h_low = h;
          for (std::size_t i = 0; i < n; ++i)
            if (p.kind[i] == ParticleKind::fluid)
              {
                const double rho0 = eos[p.material[i]].reference_density();
                h_of[i] =
                  std::min(h_cap, h * std::pow(rho0 / p.density[i], 1. / dim));
                h_max = std::max(h_max, h_of[i]);
                h_low = std::min(h_low, h_of[i]);
              }
          h_min   = h_low;
          support = 2. * h_max;
        }
      cells.build(p.position, support, 2, [this](const std::size_t i) {
        return p.kind[i] == ParticleKind::fluid ? fluid_cell_group :
                                                  boundary_cell_group;
      });
      cells_valid = true;
    }

    template <int dim>
    void
    Simulation<dim>::Implementation::renumber(
      const std::vector<std::uint32_t> &old_of_new)
    {
      p.renumber(old_of_new);
      auto permute = [&](auto &a) {
        if (a.empty())
          return;
        std::remove_reference_t<decltype(a)> b(old_of_new.size());
        for (std::size_t k = 0; k < old_of_new.size(); ++k)
          b[k] = a[old_of_new[k]];
        a.swap(b);
      };
      permute(wall_viscous_velocity);
      permute(piston_of);
      permute(inlet_of);
      for (auto &m : modules)
        m->renumbered(old_of_new);
      cells_valid = false;
    }

    template <int dim>
    double
    Simulation<dim>::Implementation::stable_time_step()
    {
      double dt = s.max_time_step > 0. ? s.max_time_step : inf;
      if (flow_active())
        {
          double            v2 = 0., a2 = 0.;
          const std::size_t n = p.n_particles();
#pragma omp parallel for num_threads(n_threads) reduction(max       \
                                                          : v2, a2) \
  schedule(static)
          for (std::size_t i = 0; i < n; ++i)
            if (p.kind[i] == ParticleKind::fluid ||
                p.kind[i] == ParticleKind::inlet)
              {
                v2 = std::max(v2, norm_square(p.velocity[i]));
                a2 = std::max(a2, norm_square(p.acceleration[i]));
              }
          for (const auto &pi : s.pistons)
            v2 = std::max(v2, std::pow(table_max_abs(pi.speed_table), 2));
          // The smallest h of the melt sets the limits (h_min = h0 at fixed
          // h).
          const double h = h_min;
          dt = std::min(dt, s.cfl_acoustic * h / (c0 + std::sqrt(v2)));
          if (a2 > 0.)
            dt = std::min(dt, s.cfl_force * std::sqrt(h / std::sqrt(a2)));
          // Cleary's term is central: besides mu lap(v) it carries the
          // longitudinal part 2 grad(div v), so compressive modes diffuse
          // 3 xi/(d+2) times faster than shear ones. Without this factor a
          // Poiseuille channel at 0.125 h^2/nu drifts away from the solution
          // (L2 error 93 % at t = L^2/nu; 0.66 % with it).
          const double stiffness = s.viscosity == ViscosityModel::cleary1998 ?
                                     3. * xi / (dim + 2.) :
                                     1.;
          if (s.viscosity != ViscosityModel::none && p.viscosity.empty())
            for (std::size_t m = 0; m < mu.size(); ++m)
              if (mu[m] > 0.)
                dt =
                  std::min(dt,
                           s.cfl_viscous * h * h * eos[m].reference_density() /
                             (mu[m] * stiffness));
          // Per-particle viscosity (mushy melt): the largest kinematic
          // viscosity of the moving particles sets the limit.
          if (s.viscosity != ViscosityModel::none && !p.viscosity.empty())
            {
              double nu_max = 0.;
#pragma omp parallel for num_threads(n_threads) reduction(max       \
                                                          : nu_max) \
  schedule(static)
              for (std::size_t i = 0; i < n; ++i)
                if (p.kind[i] == ParticleKind::fluid)
                  nu_max = std::max(nu_max, p.viscosity[i] / p.density[i]);
              if (nu_max > 0.)
                dt = std::min(dt, s.cfl_viscous * h * h / (nu_max * stiffness));
            }
        }
      const StepContext<dim> ctx = context();
      for (const auto &m : modules)
        dt = std::min(dt, m->max_time_step(ctx));
      if (!(dt < inf))
        throw std::logic_error(
          "Simulation::step: no physics limits the time step; "
          "set Flow/Maximum time step");
      return dt;
    }

    // Continuity at the drifted positions with the half-step velocities,
    // then rho^{n+1} = rho^n + dt drho/dt: with the velocity half kicks
    // around it this is leapfrog for the (v, rho) acoustic pair, hence
    // symplectic and stable up to the acoustic CFL. (Evaluating continuity
    // and momentum in one loop with predicted values makes it Heun's method
    // for that pair, which amplifies acoustic modes by (omega dt)^4/8 per
    // step: a resting column was measured to blow up within 0.3 s.)
    template <int dim>
    void
    Simulation<dim>::Implementation::update_density(const double dt)
    {
      for_pair_kernel([this](const auto &W) { continuity_rates(W); });
      const std::size_t n = p.n_particles();
#pragma omp parallel for num_threads(n_threads) schedule(static)
      for (std::size_t i = 0; i < n; ++i)
        if (p.kind[i] == ParticleKind::fluid)
          p.density[i] += dt * p.density_rate[i];
    }

    template <int dim>
    void
    Simulation<dim>::Implementation::evaluate_accelerations()
    {
      const std::size_t n = p.n_particles();
#pragma omp parallel for num_threads(n_threads) schedule(static)
      for (std::size_t i = 0; i < n; ++i)
        if (p.kind[i] == ParticleKind::fluid)
          p.pressure[i] = eos[p.material[i]].pressure(p.density[i]);
      const bool shepard_now =
        s.shepard_interval > 0 && steps > 0 && steps % s.shepard_interval == 0;
      const bool summation_now = s.interior_summation_interval > 0 &&
                                 steps > 0 &&
                                 steps % s.interior_summation_interval == 0;
      for_pair_kernel([&](const auto &W) {
        if (shepard_now)
          shepard(W);
        if (summation_now)
          interior_summation(W);
        boundary_extrapolation(W);
        momentum_rates(W);
      });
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
          Vec<dim> a_w;
          if (!piston_of.empty() && piston_of[w] > 0)
            {
              const auto &pi = s.pistons[piston_of[w] - 1];
              a_w            = table_slope(pi.speed_table, time) *
                    unit<dim>(to_vec<dim>(pi.direction));
            }
          else if (!inlet_of.empty() && inlet_of[w] > 0 &&
                   s.inlets[inlet_of[w] - 1].flow_rate <= 0.)
            a_w = table_slope(s.inlets[inlet_of[w] - 1].speed_table, time) *
                  inlets[inlet_of[w] - 1].n;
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

    // Continuity (seed eq. 16) with density diffusion, at the new positions
    // and the half-step velocities.
    template <int dim>
    template <class Kernel>
    void
    Simulation<dim>::Implementation::continuity_rates(const Kernel &W)
    {
      const double rho_ref = eos[0].reference_density();
      switch (s.density_diffusion)
        {
          case DensityDiffusion::fourtakas2019:
            continuity_pass<true>(W,
                                  DensityDiffusionFourtakas2019<dim>(s.delta,
                                                                     h,
                                                                     c0,
                                                                     eta2,
                                                                     rho_ref,
                                                                     g,
                                                                     s.tait_gamma));
            break;
          case DensityDiffusion::molteni2009:
            continuity_pass<true>(
              W, DensityDiffusionMolteni2009<dim>(s.delta, h, c0, eta2));
            break;
          default:
            continuity_pass<false>(
              W, DensityDiffusionMolteni2009<dim>(0., h, c0, eta2));
        }
    }

    // The pair loops are symmetric: each fluid pair is evaluated once (from
    // the particle that comes first in the cell list's order) and adds to
    // both particles, halving the kernel, distance and physics work of the
    // gather form; fluid-boundary pairs are gathered by the fluid particle.
    // With several threads each thread adds into its own accumulator, summed
    // in thread order afterwards: reproducible for a given thread count.
    template <int dim>
    template <bool diffuse, class Kernel, class Diffusion>
    void
    Simulation<dim>::Implementation::continuity_pass(const Kernel    &W,
                                                     const Diffusion &dd)
    {
      const std::size_t n     = p.n_particles();
      const bool        adami = s.boundary == BoundaryModel::adami2012;
      const unsigned    T     = n_threads;
      const auto       &sorted  = cells.sorted_indices();
      const std::size_t f_begin = cells.group_range(0).first,
                        f_end   = cells.group_range(0).second;
      const auto       &x = p.position;
      const auto       &v = p.velocity;
      std::fill(p.density_rate.begin(), p.density_rate.end(), 0.);
      inverse_density.resize(n);
      for (std::size_t i = 0; i < n; ++i)
        inverse_density[i] = 1. / p.density[i];
      if (T > 1)
        thread_density_rates.assign(T * n, 0.);
#pragma omp parallel num_threads(T)
      {
        double *acc = T > 1 ? thread_density_rates.data() +
                                std::size_t(omp_get_thread_num()) * n :
                              p.density_rate.data();
#pragma omp for schedule(static)
        for (std::size_t k = f_begin; k < f_end; ++k)
          {
            const std::size_t i     = sorted[k];
            const double      rho_i = p.density[i];
            const double      m_i   = p.mass[i];
            const double      V_i   = m_i * inverse_density[i];
            const Vec<dim>    v_i   = v[i];
            double            drho  = 0.;
            cells.for_each_later_neighbour(
              k,
              x,
              support,
              [&](const std::size_t j,
                  const Vec<dim>   &r,
                  const double rn) SPHCAST_ALWAYS_INLINE {
                const double F   = W.gradient_factor(rn, i, j);
                const double vrF = dot(v_i - v[j], r) * F;
                double       d_i = p.mass[j] * vrF, d_j = m_i * vrF;
                if constexpr (diffuse)
                  {
                    const double psi = dd.flux(rho_i, p.density[j], r, rn * rn, F);
                    d_i += psi * (p.mass[j] * inverse_density[j]);
                    d_j -= psi * V_i;
                  }
                drho += d_i;
                acc[j] += d_j;
              });
            // Walls weigh rho0 V0 like the fluid (see momentum_rates()).
            if (adami)
              {
                double sum = 0.;
                cells.for_each_neighbour_in_group(
                  i,
                  1,
                  x,
                  support,
                  [&](const std::size_t j, const Vec<dim> &r, const double rn) {
                    sum += dot(v_i - v[j], r) * W.gradient_factor(rn, i, j);
                  });
                drho += eos[p.material[i]].reference_density() * V0 * sum;
              }
            acc[i] += drho;
          }
      }
      if (T > 1)
        {
#pragma omp parallel for num_threads(T) schedule(static)
          for (std::size_t i = 0; i < n; ++i)
            for (unsigned t = 0; t < T; ++t)
              p.density_rate[i] += thread_density_rates[t * n + i];
        }
    }

    // Momentum (seed eq. 17): symmetric pressure term, viscosity, walls,
    // gravity; symmetric pair loop as continuity_pass().
    template <int dim>
    template <class Kernel>
    void
    Simulation<dim>::Implementation::momentum_rates(const Kernel &W)
    {
      const std::size_t n       = p.n_particles();
      const bool        adami   = s.boundary == BoundaryModel::adami2012;
      const bool        no_slip = s.slip == SlipCondition::no_slip;
               const bool        wall_riemann =
                 adami && s.wall_impact_pressure == WallImpactPressure::zhang2017;
               const ViscosityCleary1998<dim> cleary(xi, eta2);
      const ViscosityMorris1997<dim> morris(eta2);
      const ViscosityModel           visc            = s.viscosity;
      const bool                     per_particle_mu = !p.viscosity.empty();
      const bool     uniform_mu = !per_particle_mu && mu.size() == 1;
      const double   mu_ij_uniform =
        uniform_mu && mu[0] > 0. ? 4. * mu[0] * mu[0] / (mu[0] + mu[0]) : 0.;
      const unsigned T       = n_threads;
      const auto    &sorted  = cells.sorted_indices();
      const std::size_t f_begin = cells.group_range(0).first,
                        f_end   = cells.group_range(0).second;
      const auto    &x = p.position;
      const auto    &v = p.velocity;
      // Monaghan (1994) repulsion with r0 = dp and D = 0.1 c0^2: strong
      // enough to stop a particle at the sound speed's tenth (the flow's
      // scale), soft enough that its stiffness 8 D/r0^2 stays inside the
      // acoustic step.
      const double D = 0.1 * c0 * c0, r0 = dp;
      // Contact backstop behind Adami walls (WallContactForce): the same
      // repulsion with r0 = 3/4 dp.
      const double r_contact =
        adami && s.wall_contact_force == WallContactForce::monaghan1994 ?
          0.75 * dp :
          0.;
      inverse_density.resize(n);
      pressure_over_density2.resize(n);
      for (std::size_t i = 0; i < n; ++i)
        {
          inverse_density[i] = 1. / p.density[i];
          pressure_over_density2[i] =
            p.pressure[i] * inverse_density[i] * inverse_density[i];
        }
      const auto &ir   = inverse_density;
      const auto &prr  = pressure_over_density2;
      std::fill(p.acceleration.begin(), p.acceleration.end(), Vec<dim>());
      if (T > 1)
        thread_accelerations.assign(T * n, Vec<dim>());
      std::size_t pairs          = 0;
      double      contact_energy = 0.;
#pragma omp parallel num_threads(T) reduction(+ : pairs, contact_energy)
      {
        Vec<dim> *acc = T > 1 ? thread_accelerations.data() +
                                  std::size_t(omp_get_thread_num()) * n :
                                p.acceleration.data();
#pragma omp for schedule(static)
        for (std::size_t k = f_begin; k < f_end; ++k)
          {
            const std::size_t i     = sorted[k];
            const double      rho_i = p.density[i];
            const double      P_i   = prr[i];
            const double      ir_i  = ir[i];
            const double      m_i   = p.mass[i];
            const Vec<dim>    v_i   = v[i];
            const double      mu_i =
              per_particle_mu ? p.viscosity[i] : mu[p.material[i]];
            // Wall mass rho0 V0 like the fluid's: a wall particle at the
            // fluid's pressure then has the fluid's volume m/rho, and
            // sum_j V_j grad W stays zero across the wall. A fixed wall
            // volume (mass rho_w V0) pushes the fluid off the wall with a
            // force ~ P^2/(rho c^2) (measured: 0.6 m/s^2 at 10 cm of water).
            const double m0_i = eos[p.material[i]].reference_density() * V0;
            Vec<dim>     a;
            std::size_t  local_pairs = 0;
            cells.for_each_later_neighbour(
              k,
              x,
              support,
              [&](const std::size_t j,
                  const Vec<dim>   &r,
                  const double rn) SPHCAST_ALWAYS_INLINE {
                local_pairs += 2; // the pair i-j seen from both sides
                const double F    = W.gradient_factor(rn, i, j);
                const double m_j  = p.mass[j];
                // i gains -m_j c r (+ m_j s v_ij), j gains m_i c r (- ...).
                double       c    = (P_i + prr[j]) * F;
                const Vec<dim> v_ij = v_i - v[j];
                if (visc == ViscosityModel::cleary1998)
                  {
                    double mu_ij = mu_ij_uniform;
                    if (!uniform_mu)
                      {
                        const double mu_j = per_particle_mu ?
                                              p.viscosity[j] :
                                              mu[p.material[j]];
                        mu_ij = mu_i + mu_j > 0. ?
                                  4. * mu_i * mu_j / (mu_i + mu_j) :
                                  0.;
                      }
                    c -= cleary.pair_factor(
                      v_ij, r, rn * rn, ir_i * ir[j], mu_ij, F);
                  }
                Vec<dim> f = c * r;
                if (visc == ViscosityModel::morris1997)
                  {
                    const double mu_j =
                      per_particle_mu ? p.viscosity[j] : mu[p.material[j]];
                    f -= morris.pair_factor(
                           rn * rn, ir_i * ir[j], mu_i + mu_j, F) *
                         v_ij;
                  }
                a -= m_j * f;
                acc[j] += m_i * f;
              });
            cells.for_each_neighbour_in_group(
              i,
              1,
              x,
              support,
              [&](const std::size_t j, const Vec<dim> &r, const double rn) {
                ++local_pairs;
                const double F  = W.gradient_factor(rn, i, j);
                const double r2 = rn * rn;
                if (adami)
                  {
                    double c_w = P_i + prr[j];
                    if (wall_riemann && rn > 0.)
                      {
                        // Zhang, Hu & Adams (2017, JCP 335): the wall
                        // pair's pressure solves the acoustic Riemann
                        // problem between i and the dummy particle j, whose
                        // normal velocity mirrors i's about the wall's, so
                        // u_L - u_R = 2 u_n with u_n i's approach speed
                        // along r_j - r_i [m/s]. p* = p_mean + beta
                        // rho_mean u_n, beta = min(3 (u_L - u_R), c0) their
                        // low-dissipation limiter (off for separating
                        // pairs). It enters as 2 (p* - p_mean)/(rho_i
                        // rho_j): the water-hammer pressure that stops a
                        // splash particle before the continuity equation
                        // has compressed it (at 120 m/s along a die face
                        // with 20 m/s into it, rho rose 0.5 %, not the
                        // 5 % of u_n/c0, and the particle went 0.7 dp
                        // past the face; docs/casting_cases.md).
                        const double du =
                          -2. * dot(v_i - p.velocity[j], r) / rn;
                        if (du > 0.)
                          {
                            const double rho_j = p.density[j];
                            const double beta  = std::min(3. * du, c0);
                            c_w +=
                              beta * 0.5 * (rho_i + rho_j) * du * ir_i / rho_j;
                          }
                      }
                    a -= (m0_i * c_w * F) * r;
                    // Walls only: inlet buffers travel with the melt, and
                    // frozen melt turns solid beside liquid that may sit
                    // closer than r0.
                    if (rn < r_contact && rn > 0. &&
                        p.kind[j] == ParticleKind::wall)
                      {
                        // Potential per unit mass D ((q^12 - 1)/12 -
                        // (q^4 - 1)/4), q = r0/r: zero at r0, so the
                        // force enters without a jump.
                        const double q2 = r_contact * r_contact / r2,
                                     q4 = q2 * q2, q12 = q4 * q4 * q4;
                        a += (D * (q12 - q4) / r2) * r;
                        contact_energy +=
                          m_i * D * ((q12 - 1.) / 12. - (q4 - 1.) / 4.);
                      }
                    if (no_slip && mu_i > 0.)
                      {
                        const double   rho_j = p.density[j];
                        const Vec<dim> v_ij = v_i - wall_viscous_velocity[j];
                        if (visc == ViscosityModel::cleary1998)
                          a += cleary.acceleration(
                            v_ij, r, r2, m0_i, rho_i, rho_j, 2. * mu_i, F);
                        else if (visc == ViscosityModel::morris1997)
                          a += morris.acceleration(
                            v_ij, r2, m0_i, rho_i, rho_j, 2. * mu_i, F);
                      }
                  }
                else
                  {
                    if (rn < r0)
                      {
                        const double q2 = r0 * r0 / r2, q4 = q2 * q2;
                        a += (D * (q4 * q4 * q4 - q4) / r2) * r;
                      }
                    if (no_slip && mu_i > 0.)
                      {
                        const Vec<dim> v_ij = v_i - v[j];
                        if (visc == ViscosityModel::cleary1998)
                          a += cleary.acceleration(
                            v_ij, r, r2, m0_i, rho_i, rho_i, 2. * mu_i, F);
                        else if (visc == ViscosityModel::morris1997)
                          a += morris.acceleration(
                            v_ij, r2, m0_i, rho_i, rho_i, 2. * mu_i, F);
                      }
                  }
              });
            acc[i] += a;
            pairs += local_pairs;
          }
      }
#pragma omp parallel for num_threads(T) schedule(static)
      for (std::size_t i = 0; i < n; ++i)
        if (p.kind[i] == ParticleKind::fluid)
          {
            for (unsigned t = 0; t < T && T > 1; ++t)
              p.acceleration[i] += thread_accelerations[t * n + i];
            p.acceleration[i] += g;
          }
      interactions = pairs;
      wall_contact_energy = contact_energy;
    }

    // Seed eq. (19): Shepard-normalised summation density over particles of
    // the same material, self included. Re-initialises rho against the drift
    // of the continuity equation.
    template <int dim>
    template <class Kernel>
    void
    Simulation<dim>::Implementation::shepard(const Kernel &W)
    {
      const std::size_t   n = p.n_particles();
      std::vector<double> rho(n);
#pragma omp parallel for num_threads(n_threads) schedule(static)
      for (std::size_t i = 0; i < n; ++i)
        {
          rho[i] = p.density[i];
          if (p.kind[i] != ParticleKind::fluid)
            continue;
          const double W0 = W.value(0., i, i);
          double num = p.mass[i] * W0, den = p.mass[i] / p.density[i] * W0;
          cells.for_each_neighbour(i,
                                   p.position,
                                   support,
                                   [&](const std::size_t j,
                                       const Vec<dim> &,
                                       const double rn) {
                                     if (p.kind[j] != ParticleKind::fluid ||
                                         p.material[j] != p.material[i])
                                       return;
                                     const double Wij = W.value(rn, i, j);
                                     num += p.mass[j] * Wij;
                                     den += p.mass[j] / p.density[j] * Wij;
                                   });
          rho[i] = num / den;
        }
      p.density.swap(rho);
#pragma omp parallel for num_threads(n_threads) schedule(static)
      for (std::size_t i = 0; i < n; ++i)
        if (p.kind[i] == ParticleKind::fluid)
          p.pressure[i] = eos[p.material[i]].pressure(p.density[i]);
    }

    // See SceneSettings::interior_summation_interval. A particle is near
    // a free surface when the kernel gradient of its neighbours' volumes,
    // |sum_j V_j grad W_ij| h, exceeds 0.1 (zero inside a uniform melt at
    // any spacing; the kernel sum falls by about a half over h at a free
    // surface, so of the order of 0.5 on its row); it is interior when no
    // melt particle within 2h is near a free surface, so its own support
    // is complete whatever the threshold misses by a row. Of those, only
    // the particles whose offset rho - sum m W exceeds
    // SceneSettings::interior_summation_threshold are reset: below it the
    // offset is continuity's smoothing of the lattice's disorder, which the
    // summation would replace by noise.
    template <int dim>
    template <class Kernel>
    void
    Simulation<dim>::Implementation::interior_summation(const Kernel &W)
    {
      const std::size_t   n  = p.n_particles();
      const auto         &x  = p.position;
      // V0 sum_j W_ij over the resting lattice is not exactly 1 (0.99995 in
      // 2D, 0.9973 in 3D for the spline at h = 1.3 dp): dividing by it makes
      // an undisturbed melt read rho0, where 0.27 % too little in 3D would
      // be a tension of c0^2 rho0 0.0027 (2.6 kPa in the casting cases).
      double lattice_sum = 0.;
      {
        const int R      = int(std::ceil(support0 / dp));
        int       k[dim] = {};
        for (int d = 0; d < dim; ++d)
          k[d] = -R;
        while (true)
          {
            double r2 = 0.;
            for (int d = 0; d < dim; ++d)
              r2 += double(k[d]) * k[d];
            const double r = std::sqrt(r2) * dp;
            // At h0: a lattice compressed as eq. 20's h gives the same
            // sum.
            if (r < support0)
              lattice_sum += V0 * W.nominal().value(r);
            int d = 0;
            for (; d < dim; ++d)
              {
                if (++k[d] <= R)
                  break;
                k[d] = -R;
              }
            if (d == dim)
              break;
          }
      }
      std::vector<double> rho_sum(n, 0.);
      std::vector<char>   near_surface(n, 0);
#pragma omp parallel for num_threads(n_threads) schedule(static)
      for (std::size_t i = 0; i < n; ++i)
        {
          if (p.kind[i] != ParticleKind::fluid)
            continue;
          double   sum = p.mass[i] * W.value(0., i, i);
          Vec<dim> grad;
          cells.for_each_neighbour_in_group(
            i,
            0,
            x,
            support,
            [&](const std::size_t j, const Vec<dim> &r, const double rn) {
              sum += p.mass[j] * W.value(rn, i, j);
              grad +=
                (p.mass[j] / p.density[j] * W.gradient_factor(rn, i, j)) * r;
            });
          const double m_w = eos[p.material[i]].reference_density() * V0;
          cells.for_each_neighbour_in_group(
            i,
            1,
            x,
            support,
            [&](const std::size_t j, const Vec<dim> &r, const double rn) {
              sum += m_w * W.value(rn, i, j);
              grad += (V0 * W.gradient_factor(rn, i, j)) * r;
            });
          rho_sum[i]      = sum / lattice_sum;
          near_surface[i] = norm(grad) * h > 0.1;
        }
#pragma omp parallel for num_threads(n_threads) schedule(static)
      for (std::size_t i = 0; i < n; ++i)
        {
          if (p.kind[i] != ParticleKind::fluid || near_surface[i])
            continue;
          bool interior = true;
          cells.for_each_neighbour_in_group(
            i,
            0,
            x,
            support,
            [&](const std::size_t j, const Vec<dim> &, const double) {
              interior = interior && !near_surface[j];
            });
          const double rho0 = eos[p.material[i]].reference_density();
          if (interior && std::abs(p.density[i] - rho_sum[i]) >
                            s.interior_summation_threshold * rho0)
            {
              p.density[i] +=
                s.interior_summation_relaxation * (rho_sum[i] - p.density[i]);
              p.pressure[i] = eos[p.material[i]].pressure(p.density[i]);
            }
        }
    }

    template <int dim>
    template <class Kernel>
    void
    Simulation<dim>::Implementation::update_probes(const Kernel &W)
    {
      for (std::size_t k = 0; k < s.probes.size(); ++k)
        {
          if (!std::isnan(arrival[k]))
            continue;
          // Arrived when the fluid's kernel-weighted volume fraction at the
          // probe exceeds one half: the free surface has passed it.
          double filled = 0.;
          cells.for_each_point_near(
            to_vec<dim>(s.probes[k].point),
            p.position,
            support,
            [&](const std::size_t j, const Vec<dim> &, const double rn) {
              if (p.kind[j] == ParticleKind::fluid)
                filled += p.mass[j] / p.density[j] * W.value(rn);
            });
          if (filled >= 0.5)
            arrival[k] = time;
        }
    }

    template <int dim>
    void
    Simulation<dim>::Implementation::inflow_outflow(const double dt)
    {
      const std::size_t n = p.n_particles();
      // Outlets remove fluid; inlet buffer particles that crossed the inlet
      // plane become fluid.
      bool                       removed = false;
      std::vector<std::uint32_t> keep;
      if (!s.outlets.empty())
        {
          keep.reserve(n);
          for (std::size_t i = 0; i < n; ++i)
            {
              bool out = false;
              if (p.kind[i] == ParticleKind::fluid)
                for (const auto &b : s.outlets)
                  if (in_box<dim>(p.position[i], b))
                    out = true;
              if (out)
                {
                  mass_removed += p.mass[i];
                  removed = true;
                }
              else
                keep.push_back(static_cast<std::uint32_t>(i));
            }
        }
      for (std::size_t i = 0; i < n; ++i)
        if (p.kind[i] == ParticleKind::inlet)
          {
            const auto &st = inlets[inlet_of[i] - 1];
            if (dot(p.position[i] - st.centre, st.n) > 0.)
              {
                p.kind[i]   = ParticleKind::fluid;
                inlet_of[i] = 0;
                mass_injected += p.mass[i];
              }
          }
      if (removed)
        renumber(keep);
      // New layers at the back of each inlet buffer.
      for (std::size_t k = 0; k < inlets.size(); ++k)
        {
          const double speed = inlet_speed(k, time + dt);
          inlets[k].s_last += inlet_speed(k, time + 0.5 * dt) * dt;
          const double      s_min = -(n_layers - 0.5) * dp;
          const std::size_t begin = p.n_particles();
          while (inlets[k].s_last - dp >= s_min - 1e-9 * dp)
            {
              inlets[k].s_last -= dp;
              add_inlet_layer(k, inlets[k].s_last);
            }
          // Buffer particles move at the table's speed.
          for (std::size_t i = 0; i < p.n_particles(); ++i)
            if (p.kind[i] == ParticleKind::inlet && inlet_of[i] == k + 1)
              p.velocity[i] = speed * inlets[k].n;
          const std::size_t end = p.n_particles();
          if (end > begin)
            {
              wall_viscous_velocity.resize(end);
              cells_valid          = false;
              StepContext<dim> ctx = context();
              for (auto &m : modules)
                m->added(ctx, begin, end);
            }
        }
    }

    template <int dim>
    void
    Simulation<dim>::Implementation::check_leaks()
    {
      std::size_t       leaked = 0;
      const std::size_t n      = p.n_particles();
      const double      depth  = -0.5 * dp;
#pragma omp parallel for num_threads(n_threads) reduction(+ : leaked) schedule(static)
      for (std::size_t i = 0; i < n; ++i)
        {
          if (p.kind[i] != ParticleKind::fluid)
            continue;
          const Vec<dim> &x   = p.position[i];
          bool            out = false;
          for (int d = 0; d < dim; ++d)
            if (!s.periodic[d] && (x[d] < domain_lo[d] || x[d] > domain_hi[d]))
              out = true;
          if (!out && geometry->distance(x) < depth)
            out = true;
          if (!std::isfinite(x[0]))
            out = true;
          leaked += out;
        }
      n_leaked = leaked;
    }

    // Share of the fill region's fluid-space lattice sites with melt (fluid
    // or frozen) closer than dp. Melt at rest on the lattice covers every
    // site; melt that takes more room per particle than dp^d (the WCSPH
    // free-surface volume error, docs/verification.md: 6-7 % after a
    // poured jet's splash) covers them with fewer particles, which a
    // particle count against the site count (Diagnostics::
    // fill_mass_fraction) reports as a cavity that never fills. dp is the
    // lattice spacing: the farthest a site is from its nearest particle in a
    // continuous melt is dp/sqrt(2) (2D), dp sqrt(3)/2 (3D) on the lattice,
    // a little more when disordered, and a site a spacing or more beyond the
    // free surface stays empty.
    template <int dim>
    double
    Simulation<dim>::Implementation::covered_fill_fraction() const
    {
      std::vector<std::uint8_t> covered(fill_site.size(), 0);
      const std::size_t         n   = p.n_particles();
      const double              dp2 = dp * dp;
      for (std::size_t i = 0; i < n; ++i)
        {
          if (p.kind[i] != ParticleKind::fluid &&
              p.kind[i] != ParticleKind::frozen)
            continue;
          // Sites within dp of x: per direction the two lattice indices
          // around it, k0 = floor((x - origin)/dp - 1/2) and k0 + 1.
          std::array<long long, dim> k0{};
          bool                       near_box = true;
          for (int d = 0; d < dim; ++d)
            {
              const double u = (p.position[i][d] - lattice_origin[d]) / dp - 0.5;
              if (!(u > fill_first[d] - 2. && u < fill_first[d] + fill_extent[d] + 1.))
                near_box = false;
              else
                k0[d] = static_cast<long long>(std::floor(u));
            }
          if (!near_box)
            continue;
          for (int c = 0; c < (1 << dim); ++c)
            {
              std::size_t index = 0, stride = 1;
              double      r2    = 0.;
              bool        in    = true;
              for (int d = 0; d < dim; ++d)
                {
                  const long long kd = k0[d] + ((c >> d) & 1);
                  const long long ld = kd - fill_first[d];
                  if (ld < 0 || ld >= fill_extent[d])
                    in = false;
                  const double xd =
                    lattice_origin[d] + (kd + 0.5) * dp - p.position[i][d];
                  r2 += xd * xd;
                  index += static_cast<std::size_t>(ld) * stride;
                  stride *= static_cast<std::size_t>(fill_extent[d]);
                }
              if (in && r2 < dp2)
                covered[index] = 1;
            }
        }
      std::size_t n_covered = 0;
      for (std::size_t k = 0; k < covered.size(); ++k)
        n_covered += covered[k] & fill_site[k];
      return static_cast<double>(n_covered) / fill_capacity;
    }

    // ---------------------------------------------------------------- public

    template <int dim>
    Simulation<dim>::Simulation(const SceneSettings &settings)
      : impl(std::make_unique<Implementation>(settings))
    {}

    template <int dim>
    Simulation<dim>::~Simulation() = default;

    template <int dim>
    void
    Simulation<dim>::add_module(std::shared_ptr<PhysicsModule<dim>> module)
    {
      Implementation &I = *impl;
      if (!I.cells_valid)
        I.build_cells();
      I.modules.push_back(module);
      StepContext<dim> ctx = I.context();
      module->initialise(ctx);
    }

    template <int dim>
    double
    Simulation<dim>::step()
    {
      // Phases of the profile (SectionTimer: one clock read per boundary).
      static const unsigned int t_search = SectionTimer::section(
                                  "sph_neighbour_search"),
                                t_forces =
                                  SectionTimer::section("sph_forces"),
                                t_integrate =
                                  SectionTimer::section("sph_integration");
      SectionTimer::Scope timer(t_integrate);
      Implementation     &I  = *impl;
      auto               &p  = I.p;
      const double        dt = I.stable_time_step();
      I.last_dt              = dt;
      const std::size_t n    = p.n_particles();
      const bool        flow = I.flow_active();

      if (flow)
        {
          // Kick-drift-kick: v^{n+1/2} = v^n + dt/2 a^n, x^{n+1} = x^n +
          // dt v^{n+1/2}; rho^{n+1} from continuity at (x^{n+1}, v^{n+1/2});
          // a^{n+1} at (x^{n+1}, rho^{n+1}, v^{n+1/2}); v^{n+1} = v^{n+1/2} +
          // dt/2 a^{n+1}. The viscous term sees the half-step velocity, a
          // first-order lag in a term that only dissipates.
#pragma omp parallel for num_threads(I.n_threads) schedule(static)
          for (std::size_t i = 0; i < n; ++i)
            {
              if (p.kind[i] == ParticleKind::fluid)
                {
                  p.velocity[i] += (0.5 * dt) * p.acceleration[i];
                  p.position[i] += dt * p.velocity[i];
                }
              else if (p.kind[i] == ParticleKind::inlet)
                p.position[i] += dt * p.velocity[i];
            }
          for (std::size_t k = 0; k < I.s.pistons.size(); ++k)
            {
              const auto    &pi = I.s.pistons[k];
              const Vec<dim> e  = unit<dim>(to_vec<dim>(pi.direction));
              const double   v_mid =
                table_value(pi.speed_table, I.time + 0.5 * dt);
              for (std::size_t i = 0; i < n; ++i)
                if (I.piston_of[i] == k + 1)
                  {
                    p.position[i] += (v_mid * dt) * e;
                    p.velocity[i] = v_mid * e;
                  }
            }
          // Periodic directions: wrap into the period.
          for (int d = 0; d < dim; ++d)
            if (I.s.periodic[d])
              {
                const double lo = I.s.domain.lower[d],
                             L  = I.s.domain.upper[d] - lo;
                for (std::size_t i = 0; i < n; ++i)
                  p.position[i][d] -=
                    L * std::floor((p.position[i][d] - lo) / L);
              }
          I.inflow_outflow(dt);
          I.cells_valid = false;
        }
      else if (I.s.flow_enabled)
        // Past Flow/End time the melt rests: what motion was left (the
        // settled pool's acoustic jitter) is dropped, so that advection
        // does not continue in the thermal fields' outputs. The cell list
        // is built once more on the final positions, then kept.
        for (std::size_t i = 0; i < n; ++i)
          if (p.kind[i] == ParticleKind::fluid ||
              p.kind[i] == ParticleKind::inlet)
            {
              p.velocity[i]     = Vec<dim>();
              p.acceleration[i] = Vec<dim>();
            }

      timer.switch_to(t_search);
      if (!I.cells_valid)
        {
          if (I.s.reorder_interval > 0 && I.steps % I.s.reorder_interval == 0)
            {
              I.build_cells();
              const std::vector<std::uint32_t> order = I.cells.sorted_indices();
              I.renumber(order);
            }
          I.build_cells();
        }

      StepContext<dim> ctx = I.context();
      timer.switch_to(t_forces);
      if (flow)
        {
          I.update_density(dt);
          I.evaluate_accelerations();
          const std::size_t m = p.n_particles();
#pragma omp parallel for num_threads(I.n_threads) schedule(static)
          for (std::size_t i = 0; i < m; ++i)
            if (p.kind[i] == ParticleKind::fluid)
              p.velocity[i] += (0.5 * dt) * p.acceleration[i];
        }
      // Each module is its own section ("module:" + name), the melt-mould
      // exchange apart from the heat conduction.
      for (auto &mod : I.modules)
        {
          timer.switch_to(SectionTimer::section("module:" + mod->name()));
          mod->compute_rates(ctx);
        }
      for (auto &mod : I.modules)
        {
          timer.switch_to(SectionTimer::section("module:" + mod->name()));
          mod->integrate(ctx);
        }
      timer.switch_to(t_integrate);

      I.time += dt;
      ++I.steps;
      if (I.s.leak_check_interval > 0 && I.steps % I.s.leak_check_interval == 0)
        I.check_leaks();
      if (!I.s.probes.empty())
        {
          if (I.s.kernel == KernelType::cubic_spline)
            I.update_probes(CubicSplineKernel<dim>(I.h));
          else
            I.update_probes(WendlandC2Kernel<dim>(I.h));
        }
      return dt;
    }

    template <int dim>
    double
    Simulation<dim>::time() const
    {
      return impl->time;
    }

    template <int dim>
    unsigned long
    Simulation<dim>::n_steps() const
    {
      return impl->steps;
    }

    template <int dim>
    const Particles<dim> &
    Simulation<dim>::particles() const
    {
      return impl->p;
    }

    template <int dim>
    Particles<dim> &
    Simulation<dim>::particles()
    {
      return impl->p;
    }

    template <int dim>
    std::size_t
    Simulation<dim>::n_fluid_particles() const
    {
      return static_cast<std::size_t>(std::count(impl->p.kind.begin(),
                                                 impl->p.kind.end(),
                                                 ParticleKind::fluid));
    }

    template <int dim>
    Diagnostics
    Simulation<dim>::diagnostics() const
    {
      const Implementation &I = *impl;
      const auto           &p = I.p;
      Diagnostics           r;
      double            ke = 0., pe = 0., ee = 0., mass = 0., err = 0., v2 = 0.;
      std::size_t       in_fill = 0;
      const bool        fill    = I.fill_capacity > 0;
      const std::size_t n       = p.n_particles();
#pragma omp parallel for num_threads(I.n_threads) reduction(+ : ke, pe, ee, mass, in_fill) reduction(max : err, v2) schedule(static)
      for (std::size_t i = 0; i < n; ++i)
        {
          // Frozen melt stays in the mass ledger (it is still inside) and
          // fills the cavity as much as liquid does (a chill freezing the
          // first melt must not make the fill fraction fall), but neither
          // moves nor stores elastic energy.
          if (p.kind[i] == ParticleKind::frozen)
            {
              mass += p.mass[i];
              if (fill && in_box<dim>(p.position[i], I.s.fill_region))
                ++in_fill;
            }
          if (p.kind[i] != ParticleKind::fluid)
            continue;
          const double m = p.mass[i];
          const auto  &e = I.eos[p.material[i]];
          ke += 0.5 * m * norm_square(p.velocity[i]);
          pe -= m * dot(I.g, p.position[i]);
          ee += m * e.specific_elastic_energy(p.density[i]);
          mass += m;
          err =
            std::max(err, std::abs(p.density[i] / e.reference_density() - 1.));
          v2 = std::max(v2, norm_square(p.velocity[i]));
          if (fill && in_box<dim>(p.position[i], I.s.fill_region))
            ++in_fill;
        }
      r.kinetic_energy    = ke;
      r.potential_energy  = pe;
      r.elastic_energy    = ee;
      r.wall_contact_energy = I.wall_contact_energy;
      r.mass_inside       = mass;
      r.mass_injected     = I.mass_injected;
      r.mass_removed      = I.mass_removed;
      r.n_leaked          = I.n_leaked;
      r.max_density_error = err;
      r.max_speed         = std::sqrt(v2);
      r.fill_mass_fraction =
        fill ? std::min(1., static_cast<double>(in_fill) / I.fill_capacity) :
               0.;
      r.fill_fraction = fill ? I.covered_fill_fraction() : 0.;
      return r;
    }

    template <int dim>
    std::vector<std::string>
    Simulation<dim>::physics() const
    {
      const SceneSettings     &s = impl->s;
      std::vector<std::string> names;
      if (s.flow_enabled)
        {
          names.push_back("continuity");
          names.push_back("momentum");
          names.push_back("equation_of_state_tait");
          if (s.viscosity == ViscosityModel::cleary1998)
            names.push_back("viscosity_cleary1998");
          else if (s.viscosity == ViscosityModel::morris1997)
            names.push_back("viscosity_morris1997");
          names.push_back(s.boundary == BoundaryModel::adami2012 ?
                            "boundary_adami2012" :
                            "boundary_monaghan1994");
          if (s.boundary == BoundaryModel::adami2012 &&
              s.wall_impact_pressure == WallImpactPressure::zhang2017)
            names.push_back("wall_riemann_pressure_zhang2017");
          if (s.boundary == BoundaryModel::adami2012 &&
              s.wall_contact_force == WallContactForce::monaghan1994)
            names.push_back("wall_contact_monaghan1994");
          if (s.density_diffusion == DensityDiffusion::molteni2009)
            names.push_back("delta_sph_molteni2009");
          else if (s.density_diffusion == DensityDiffusion::fourtakas2019)
            names.push_back("delta_sph_fourtakas2019");
          if (norm(impl->g) > 0.)
            names.push_back("gravity");
          if (s.shepard_interval > 0)
            names.push_back("shepard_reinitialisation");
          if (s.interior_summation_interval > 0)
            names.push_back("interior_summation_density");
          if (s.variable_smoothing_length)
            names.push_back("variable_smoothing_length");
          if (!s.inlets.empty())
            names.push_back("inflow");
          if (!s.outlets.empty())
            names.push_back("outflow");
          if (!s.pistons.empty())
            names.push_back("piston");
        }
      names.push_back("neighbour_search");
      for (const auto &m : impl->modules)
        names.push_back(m->name());
      return names;
    }

    template <int dim>
    std::vector<std::string>
    Simulation<dim>::probe_names() const
    {
      std::vector<std::string> names;
      for (const auto &pr : impl->s.probes)
        names.push_back(pr.name);
      return names;
    }

    template <int dim>
    std::vector<double>
    Simulation<dim>::probe_arrival_times() const
    {
      return impl->arrival;
    }

    template <int dim>
    double
    Simulation<dim>::smoothing_length() const
    {
      return impl->h;
    }

    template <int dim>
    const std::vector<double> &
    Simulation<dim>::smoothing_lengths() const
    {
      return impl->h_of;
    }

    template <int dim>
    double
    Simulation<dim>::particle_spacing() const
    {
      return impl->dp;
    }

    template <int dim>
    std::pair<Vec<dim>, Vec<dim>>
    Simulation<dim>::domain() const
    {
      return {impl->domain_lo, impl->domain_hi};
    }

    template <int dim>
    double
    Simulation<dim>::sound_speed() const
    {
      return impl->c0;
    }

    template <int dim>
    double
    Simulation<dim>::cleary_xi() const
    {
      return impl->xi;
    }

    template <int dim>
    const CellList<dim> &
    Simulation<dim>::cell_list() const
    {
      return impl->cells;
    }

    template <int dim>
    double
    Simulation<dim>::bytes_per_particle() const
    {
      const Implementation &I = *impl;
      const std::size_t     n = std::max<std::size_t>(I.p.n_particles(), 1);
      const std::size_t     bytes =
        I.p.memory_consumption() + I.cells.memory_consumption() +
        I.wall_viscous_velocity.capacity() * sizeof(Vec<dim>) +
        I.piston_of.capacity() + I.inlet_of.capacity() +
        (I.inverse_density.capacity() + I.pressure_over_density2.capacity() +
         I.thread_density_rates.capacity()) *
          sizeof(double) +
        I.thread_accelerations.capacity() * sizeof(Vec<dim>);
      return static_cast<double>(bytes) / n;
    }

    template <int dim>
    std::size_t
    Simulation<dim>::n_interactions() const
    {
      return impl->interactions;
    }

    template <int dim>
    const SceneSettings &
    Simulation<dim>::settings() const
    {
      return impl->s;
    }

    template <int dim>
    void
    Simulation<dim>::save_state(StateArchive &a) const
    {
      using namespace state_io;
      const Implementation &I = *impl;
      const Particles<dim> &p = I.p;
      const std::string     P = "sph/particles/";
      a.put_integer("sph/dimension", dim);
      put_vecs<dim>(a, P + "position", p.position);
      put_vecs<dim>(a, P + "velocity", p.velocity);
      put_vecs<dim>(a, P + "acceleration", p.acceleration);
      a.put_reals(P + "density", p.density);
      a.put_reals(P + "density_rate", p.density_rate);
      a.put_reals(P + "pressure", p.pressure);
      a.put_reals(P + "mass", p.mass);
      put_ints(a, P + "kind", p.kind);
      put_ints(a, P + "material", p.material);
      put_ints(a, P + "id", p.id);
      a.put_reals(P + "enthalpy", p.enthalpy);
      a.put_reals(P + "enthalpy_rate", p.enthalpy_rate);
      a.put_reals(P + "temperature", p.temperature);
      a.put_reals(P + "solid_fraction", p.solid_fraction);
      a.put_reals(P + "viscosity", p.viscosity);
      a.put_integer(P + "next_id", static_cast<std::int64_t>(p.next_id));
      a.put_integers(P + "flags",
                     {p.heat_enabled ? 1 : 0,
                      p.solidification_enabled ? 1 : 0});
      a.put_real(P + "viscosity_of_new_particles",
                 p.viscosity_of_new_particles);

      put_vecs<dim>(a, "sph/wall_viscous_velocity", I.wall_viscous_velocity);
      put_ints(a, "sph/piston_of", I.piston_of);
      put_ints(a, "sph/inlet_of", I.inlet_of);
      std::vector<double> s_last;
      for (const auto &in : I.inlets)
        s_last.push_back(in.s_last);
      a.put_reals("sph/inlets/s_last", std::move(s_last));

      a.put_real("sph/time", I.time);
      a.put_integer("sph/steps", static_cast<std::int64_t>(I.steps));
      a.put_real("sph/last_dt", I.last_dt);
      a.put_reals("sph/mass_ledger", {I.mass_injected, I.mass_removed});
      a.put_integers("sph/counters",
                     {static_cast<std::int64_t>(I.n_leaked),
                      static_cast<std::int64_t>(I.interactions),
                      static_cast<std::int64_t>(I.fill_capacity),
                      I.cells_valid ? 1 : 0});
      a.put_reals("sph/probe_arrival", I.arrival);
      a.put_integer("sph/n_modules",
                    static_cast<std::int64_t>(I.modules.size()));
      for (std::size_t k = 0; k < I.modules.size(); ++k)
        {
          const std::string prefix = "sph/modules/" + std::to_string(k) + "_" +
                                     I.modules[k]->name() + "/";
          a.put_text(prefix + "name", I.modules[k]->name());
          I.modules[k]->save_state(a, prefix);
        }
    }

    template <int dim>
    void
    Simulation<dim>::load_state(const StateArchive &a)
    {
      using namespace state_io;
      Implementation &I = *impl;
      Particles<dim> &p = I.p;
      if (a.integer("sph/dimension") != dim)
        throw std::runtime_error("the saved SPH state is of another "
                                 "dimension");
      if (a.integer("sph/n_modules") != static_cast<long>(I.modules.size()))
        throw std::runtime_error("the saved SPH state has another set of "
                                 "physics modules");
      if (a.integers("sph/counters").size() != 4 ||
          a.integers("sph/counters")[2] !=
            static_cast<std::int64_t>(I.fill_capacity) ||
          a.reals("sph/inlets/s_last").size() != I.inlets.size() ||
          a.reals("sph/probe_arrival").size() != I.arrival.size())
        throw std::runtime_error("the saved SPH state is of another scene");

      const std::string P = "sph/particles/";
      p.position          = get_vecs<dim>(a, P + "position");
      const std::size_t n = p.position.size();
      p.velocity          = get_vecs<dim>(a, P + "velocity");
      p.acceleration      = get_vecs<dim>(a, P + "acceleration");
      p.density           = a.reals(P + "density");
      p.density_rate      = a.reals(P + "density_rate");
      p.pressure          = a.reals(P + "pressure");
      p.mass              = a.reals(P + "mass");
      p.kind              = get_ints<ParticleKind>(a, P + "kind");
      p.material          = get_ints<std::uint8_t>(a, P + "material");
      p.id                = get_ints<std::uint64_t>(a, P + "id");
      p.enthalpy          = a.reals(P + "enthalpy");
      p.enthalpy_rate     = a.reals(P + "enthalpy_rate");
      p.temperature       = a.reals(P + "temperature");
      p.solid_fraction    = a.reals(P + "solid_fraction");
      p.viscosity         = a.reals(P + "viscosity");
      p.next_id         = static_cast<std::uint64_t>(a.integer(P + "next_id"));
      const auto &flags = a.integers(P + "flags");
      p.heat_enabled    = flags.at(0) != 0;
      p.solidification_enabled     = flags.at(1) != 0;
      p.viscosity_of_new_particles = a.real(P + "viscosity_of_new_particles");
      for (const std::size_t m : {p.velocity.size(),
                                  p.acceleration.size(),
                                  p.density.size(),
                                  p.density_rate.size(),
                                  p.pressure.size(),
                                  p.mass.size(),
                                  p.kind.size(),
                                  p.material.size(),
                                  p.id.size()})
        check_size("sph/particles", m, n);
      for (const auto *v : {&p.enthalpy,
                            &p.enthalpy_rate,
                            &p.temperature,
                            &p.solid_fraction,
                            &p.viscosity})
        if (!v->empty())
          check_size("sph/particles", v->size(), n);

      I.wall_viscous_velocity = get_vecs<dim>(a, "sph/wall_viscous_velocity");
      I.piston_of             = get_ints<std::uint8_t>(a, "sph/piston_of");
      I.inlet_of              = get_ints<std::uint8_t>(a, "sph/inlet_of");
      const auto &s_last      = a.reals("sph/inlets/s_last");
      for (std::size_t k = 0; k < I.inlets.size(); ++k)
        I.inlets[k].s_last = s_last[k];

      I.time               = a.real("sph/time");
      I.steps              = static_cast<unsigned long>(a.integer("sph/steps"));
      I.last_dt            = a.real("sph/last_dt");
      const auto &ledger   = a.reals("sph/mass_ledger");
      I.mass_injected      = ledger.at(0);
      I.mass_removed       = ledger.at(1);
      const auto &counters = a.integers("sph/counters");
      I.n_leaked           = static_cast<std::size_t>(counters[0]);
      I.interactions       = static_cast<std::size_t>(counters[1]);
      I.arrival            = a.reals("sph/probe_arrival");

      for (std::size_t k = 0; k < I.modules.size(); ++k)
        {
          const std::string prefix = "sph/modules/" + std::to_string(k) + "_" +
                                     I.modules[k]->name() + "/";
          if (!a.contains(prefix + "name"))
            throw std::runtime_error("the saved SPH state lacks the module " +
                                     I.modules[k]->name());
          I.modules[k]->load_state(a, prefix);
        }
      // The cell list is a function of the positions: rebuilt, it is the
      // one the saving run held. Left invalid where that run's was (then
      // the next step rebuilds it, reordering on its schedule).
      I.cells_valid = false;
      if (counters[3] != 0)
        I.build_cells();
    }

    template class Simulation<2>;
    template class Simulation<3>;
  } // namespace sph
} // namespace sphcast
