#ifndef sphcast_sph_scene_settings_h
#define sphcast_sph_scene_settings_h

#include <array>
#include <string>
#include <utility>
#include <vector>

namespace sphcast
{
  namespace sph
  {
    /// A point or direction; in 2D the third component is ignored [m].
    using Point3 = std::array<double, 3>;

    /// Smoothing kernel.
    enum class KernelType
    {
      cubic_spline, ///< Monaghan 1992, seed eq. (7)
      wendland_c2   ///< Wendland 1995
    };

    /// Viscous term of the momentum equation.
    enum class ViscosityModel
    {
      cleary1998, ///< seed eq. (17), factor xi
      morris1997, ///< Morris, Fox, Zhu 1997
      none        ///< inviscid
    };

    /// How walls act on the fluid.
    enum class BoundaryModel
    {
      adami2012,   ///< dummy particles, extrapolated p and v
      monaghan1994 ///< repulsive force from one layer of wall particles
    };

    /**
     * Whether the fluid-wall pressure of Adami walls responds to a melt
     * particle's approach speed towards a wall particle.
     */
    enum class WallImpactPressure
    {
      /// The extrapolated pressure alone: a particle is stopped only once
      /// the continuity equation has compressed it.
      none,
      /// Zhang, Hu & Adams (2017): the pair's pressure is the solution of
      /// the acoustic Riemann problem between the particle and its
      /// mirrored state in the wall, p* = p_mean + beta rho u_n (u_n the
      /// approach speed, beta = min(3 u_n, c0) their low-dissipation
      /// limiter, zero for separating pairs): the water-hammer pressure
      /// that stops a particle at the wall.
      zhang2017
    };

    /**
     * Short-range repulsion between a melt particle and an Adami wall
     * particle, behind the wall pressure.
     */
    enum class WallContactForce
    {
      /// The wall pressure alone.
      none,
      /// Monaghan's (1994) repulsion, D ((r0/r)^12 - (r0/r)^4) / r with
      /// D = 0.1 c0^2 and r0 = 3/4 dp, from a wall particle (not frozen
      /// melt, not an inlet buffer) closer than r0:
      /// a backstop that acts only where a particle has come within a
      /// quarter spacing of the wall surface, which melt resting on a wall
      /// (one spacing from the first wall row) never does. The Adami wall
      /// repels only once continuity has compressed the particle; near a
      /// free surface (p ~ 0, or a film in tension) it lets particles creep
      /// onto the first wall row, where the kernel gradient vanishes.
      /// A force from a potential: it stores energy, returned
      /// (Diagnostics::wall_contact_energy), and creates none.
      monaghan1994
    };

    /// Tangential condition at walls (Adami 2012 only).
    enum class SlipCondition
    {
      no_slip,
      free_slip
    };

    /// Density diffusion in the continuity equation.
    enum class DensityDiffusion
    {
      none,
      molteni2009,  ///< Molteni & Colagrossi 2009
      fourtakas2019 ///< Fourtakas et al. 2019: hydrostatic part removed
    };

    /// A fluid material [SI].
    struct FluidMaterial
    {
      /// Reference density rho0 [kg/m^3].
      double density = 1000.;
      /// Dynamic viscosity mu [Pa s].
      double viscosity = 1e-3;
    };

    /// Axis-aligned box [m].
    struct Box
    {
      Point3 lower{};
      Point3 upper{};
    };

    /// A box of fluid particles of one material.
    struct FluidBlock
    {
      Box          box;
      unsigned int material = 0;
      /// Initial velocity [m/s].
      Point3 velocity{};
    };

    /**
     * A tank: wall layers outside its faces, fluid space inside. With
     * open_top the face of largest last coordinate (y in 2D, z in 3D) is
     * missing and the side walls rise to the domain's top.
     */
    struct Container
    {
      Box  box;
      bool open_top = false;
    };

    /// Half-space wall: solid on the side opposite to @p normal [m].
    struct Plane
    {
      Point3 point{};
      /// Points into the fluid space.
      Point3 normal{{0., 1., 0.}};
    };

    /**
     * Cylinder between axis points a and b of given radius (2D: disc of
     * centre a). solid = true: an obstacle; false: a pipe or cup whose
     * inside is fluid space and whose outside (within the wall thickness) is
     * wall.
     */
    struct Cylinder
    {
      Point3 a{};
      Point3 b{};
      double radius = 0.;
      bool   solid  = true;
    };

    /**
     * A closed surface: STL (ASCII or binary) in 3D, a closed polyline
     * (`x y` per line) in 2D; coordinates times scale plus translation [m].
     * fluid_inside: a mould cavity (walls outside, the inside may be filled);
     * otherwise a solid obstacle (walls inside).
     */
    struct SurfaceFile
    {
      std::string file;
      double      scale = 1.;
      Point3      translation{};
      bool        fluid_inside = true;
      /// Fill the inside with fluid particles (cavity only).
      bool fill = false;
    };

    /// Piecewise-linear table of (time [s], value) pairs, constant outside.
    using TimeTable = std::vector<std::pair<double, double>>;

    /**
     * An inlet: a disc (3D) or segment (2D) of given radius centred at
     * `centre`, emitting particles along `direction` at the speed of
     * speed_table, or at flow_rate / area when flow_rate > 0.
     */
    struct Inlet
    {
      Point3 centre{};
      Point3 direction{{0., 1., 0.}};
      /// Radius (3D) or half width (2D) [m].
      double radius = 0.;
      /// Speed along direction over time [s -> m/s].
      TimeTable speed_table;
      /// Volumetric flow rate [m^3/s] (2D: [m^2/s] per unit depth); <= 0:
      /// use speed_table.
      double       flow_rate = 0.;
      unsigned int material  = 0;
    };

    /**
     * The lattice sites across an inlet of @p radius [m] at spacing @p dp
     * [m], as offsets (u, v) [m] along the two tangents of its plane (2D:
     * v = 0, one tangent): m = round(2 radius / dp) sites a side, dp apart
     * and centred, those strictly within the radius (3D). The inlet emits a
     * particle from each, so its area is their number times dp^(dim-1).
     */
    template <int dim>
    std::vector<std::array<double, 2>>
    inlet_cross_section(double radius, double dp);

    /// A box of wall particles moving along direction at speed_table.
    struct Piston
    {
      Box       box;
      Point3    direction{{1., 0., 0.}};
      TimeTable speed_table;
    };

    /**
     * A point probe: the melt's pressure, velocity, density (and
     * temperature, solid fraction) interpolated at a point, and the first
     * time melt covered it (ProbeSet).
     */
    struct Probe
    {
      std::string name;
      /// Position [m].
      Point3 point{};
    };

    /**
     * A wall pressure sensor: the mean melt pressure over a face on a wall
     * (a disc in 3D, a segment in 2D) (ProbeSet).
     */
    struct WallPressureSensor
    {
      std::string name;
      /// Centre of the face, on the wall surface [m].
      Point3 centre{};
      /// Normal of the face, from the wall into the cavity [-] (any length).
      Point3 normal{};
      /// Diameter of the face (2D: its length) [m].
      double diameter = 0.;
    };

    /**
     * A level gauge: how far from its start along the segment start-end
     * the melt reaches (ProbeSet).
     */
    struct LevelGauge
    {
      std::string name;
      /// Ends of the gauge [m]; the level is measured from start.
      Point3 start{}, end{};
    };

    /**
     * Dimension-independent description of an SPH scene, as read from the
     * `Geometry`, `Flow`, `Melt`, `Inflow`, `Outflow` and `Probes` sections
     * (apps/sph_parameters.cc). SI units; 2D scenes ignore third components
     * and count mass per metre of depth.
     */
    struct SceneSettings
    {
      /// 2 or 3.
      int dimension = 2;

      // ---- materials
      std::vector<FluidMaterial> materials{FluidMaterial()};

      // ---- geometry
      /// Particle spacing dp [m].
      double                   particle_spacing = 0.001;
      std::vector<FluidBlock>  fluid_blocks;
      std::vector<Container>   containers;
      std::vector<Box>         solid_boxes;
      std::vector<Plane>       planes;
      std::vector<Cylinder>    cylinders;
      std::vector<SurfaceFile> surfaces;
      std::vector<Piston>      pistons;
      /// Domain: leak detection box, periodic period; empty (lower == upper):
      /// the bounding box of the initial particles grown by 10%.
      Box domain;
      /// Periodic directions (period = domain extent).
      std::array<bool, 3> periodic{{false, false, false}};
      /// Wall layers; 0: as many as the support radius needs.
      unsigned int n_wall_layers = 0;
      /// Refuse scenes with more particles than this (a mistyped scale).
      double max_particles = 5e7;

      // ---- flow
      /// Solve continuity and momentum; false: particles rest (thermal only).
      bool flow_enabled = true;
      /// Time after which the melt is at rest [s]: continuity and momentum
      /// stop, velocities are zero and the run goes on thermal only (a
      /// filled casting solidifying, at the heat's step instead of the
      /// acoustic one); <= 0: the flow runs to the end.
      double flow_end_time = 0.;
      /// Whether continuity and momentum run in a step starting at @p time
      /// [s] (Flow/Enabled, before Flow/End time).
      bool
      flow_active_at(const double time) const
      {
        return flow_enabled && (!(flow_end_time > 0.) || time < flow_end_time);
      }
      KernelType kernel = KernelType::cubic_spline;
      /// Smoothing length over particle spacing h/dp [-].
      double         h_over_dp = 1.3;
      ViscosityModel viscosity = ViscosityModel::cleary1998;
      /// Cleary factor xi [-]; <= 0: the effective value measured with
      /// Poiseuille start-up at h = 1.3 dp, 4.6 (2D) and 5.6 (3D); the
      /// Taylor-consistent d + 2 leaves the flow 13-16 % too fast.
      double        cleary_xi = 0.;
      BoundaryModel boundary  = BoundaryModel::adami2012;
      /// Approach-speed (Riemann) part of the wall pressure (Adami 2012
      /// only).
      WallImpactPressure wall_impact_pressure = WallImpactPressure::none;
      /// Backstop repulsion from Adami wall particles closer than 3/4 dp.
      WallContactForce wall_contact_force = WallContactForce::monaghan1994;
      SlipCondition    slip               = SlipCondition::no_slip;
      DensityDiffusion density_diffusion  = DensityDiffusion::fourtakas2019;
      /// delta-SPH coefficient delta [-].
      double delta = 0.1;
      /// Gravity [m/s^2].
      Point3 gravity{{0., -9.81, 0.}};
      /// Artificial sound speed c0 [m/s]; <= 0: 10 times the largest of
      /// sqrt(2 g H) over the fluid's height and the inlet speeds.
      double sound_speed = 0.;
      /// Tait exponent gamma [-].
      double tait_gamma = 7.;
      /// Time-step factors: acoustic (h/(c+|v|)), force (sqrt(h/|a|)) and
      /// viscous (h^2/nu) [-].
      double cfl_acoustic = 0.25;
      double cfl_force    = 0.25;
      double cfl_viscous  = 0.125;
      /// Upper bound on the step [s]; <= 0: none.
      double max_time_step = 0.;
      /// Shepard density re-initialisation (seed eq. 19) every this many
      /// steps; 0: never.
      unsigned int shepard_interval = 0;
      /**
       * Variable smoothing length (seed eq. 20): h_i = h0 (rho0/rho_i)^(1/d)
       * per melt particle, h0 = h_over_dp dp on walls, and each pair's
       * kernel at h_ij = (h_i + h_j)/2, so the pair terms stay symmetric
       * and momentum is conserved. Applies to the flow's sums (continuity,
       * momentum, wall extrapolation, Shepard, interior summation); heat
       * conduction, density diffusion's h and the probes keep h0. h_i is
       * capped where the support would reach past the wall layers.
       */
      bool variable_smoothing_length = false;
      /**
       * Every this many steps, melt particles whose kernel support is
       * complete (no particle near a free surface within 2h) take the
       * summation density sum_j m_j W_ij over melt and boundary particles
       * (boundaries weigh rho0 V0, as in the continuity equation); 0:
       * never. Continuity tracks the change of that sum exactly, so
       * rho - sum m W is a per-particle constant but for density
       * diffusion and the time step: a particle that was at a free
       * surface (the sides of a poured stream, a splash) keeps the
       * deficit of its truncated support as an excess density once it is
       * inside the melt, and the melt settles at p = 0 taking more room
       * than m/rho0 (7 % in a poured cavity). Free-surface particles keep
       * their continuity density (their sum is truncated). Only particles
       * whose offset exceeds interior_summation_threshold are reset.
       * Default 20 (the same cadence as the Shepard option): a poured
       * cavity then holds its lattice sites in particles to 1 % while the
       * dam break, the hydrostatic column and the closed tank's energy
       * stay as with continuity alone (docs/verification.md, fill
       * tracking); 0 restores continuity alone.
       */
      unsigned int interior_summation_interval = 20;
      /**
       * Reset only where |rho - sum m W| > this times rho0 [-]. The flow's
       * own offsets (the lattice's disorder, compression at c0 >= 10 v) stay
       * below 1 %; a particle buried after a free-surface history carries
       * 10-30 %. 0: every interior particle takes the summation density,
       * which also replaces continuity's smoothing of the disorder
       * (hydrostatic rms 1.6 % instead of 0.5 %).
       */
      double interior_summation_threshold = 0.02;
      /**
       * Share of the offset removed at each interior summation [-]: 1 sets
       * rho to the summation at once; below 1 the correction spreads over
       * several intervals, so a region the melt over-filled contracts
       * without the tension pulse of an instant reset (in the poured box
       * 0.25 keeps the largest density error at continuity's 10 %, 1 raises
       * it to 18 %).
       */
      double interior_summation_relaxation = 0.25;
      /// Renumber particles by cell every this many steps; 0: never.
      unsigned int reorder_interval = 25;
      /// Leak check every this many steps (diagnostic only).
      unsigned int leak_check_interval = 1;
      /// OpenMP threads; 0: the OpenMP default.
      unsigned int n_threads = 0;

      // ---- inflow / outflow
      std::vector<Inlet> inlets;
      /// Boxes that remove fluid particles entering them.
      std::vector<Box> outlets;

      // ---- tracking
      /// Cavity whose fill fraction is tracked; empty: none.
      Box fill_region;
      /// Point probes, wall pressure sensors and level gauges.
      std::vector<Probe>              probes;
      std::vector<WallPressureSensor> wall_pressure_sensors;
      std::vector<LevelGauge>         level_gauges;

      // ---- thermal hand-over (the heat module owns the physics)
      bool heat_enabled           = false;
      bool solidification_enabled = false;
    };
  } // namespace sph
} // namespace sphcast

#endif
