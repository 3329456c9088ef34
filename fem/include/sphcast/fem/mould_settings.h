#ifndef sphcast_fem_mould_settings_h
#define sphcast_fem_mould_settings_h

#include <array>
#include <sphcast/common/units.h>
#include <sphcast/fem/mould_boundary.h>
#include <sphcast/fem/mould_material.h>
#include <sphcast/fem/piecewise_linear.h>
#include <string>
#include <utility>
#include <vector>

namespace dealii
{
  class ParameterHandler;
}

namespace sphcast
{
  namespace fem
  {
    /// Time integration of the semi-discrete heat equation.
    enum class TimeScheme
    {
      /// One-step theta scheme with a Newton/Picard loop per step.
      theta,
      /// SUNDIALS ARKODE, adaptive diagonally implicit Runge-Kutta.
      arkode
    };

    /// How the heat-capacity (mass) term of the semi-discrete heat equation
    /// is integrated.
    enum class MassMatrix
    {
      /**
       * Nodal (Gauss-Lobatto, for Q1 the vertex) quadrature, whose points
       * are the support points of FE_Q: the capacity matrix is diagonal with
       * positive entries, so a sudden surface load cannot pull a node below
       * its neighbours' temperatures (no undershoot on coarse Q1 cells).
       */
      lumped,
      /// Gauss quadrature of degree 2p+1: the consistent (full) matrix.
      consistent
    };

    /**
     * One phase of a die-casting cycle: for @p duration the cavity surface
     * exchanges heat with @p temperature through @p heat_transfer_coefficient
     * (melt contact, solidification, spray, open or closed die).
     */
    struct CyclePhase
    {
      /// Name (for logs).
      std::string name;
      /// Duration [s].
      double duration = 0.;
      /// Heat-transfer coefficient on the cavity [W/(m^2 K)].
      double heat_transfer_coefficient = 0.;
      /// Temperature the cavity surface sees [K].
      double temperature = celsius_to_kelvin(20.);

      /**
       * One entry `name: duration [s], h [W/(m^2 K)], T [°C]` of
       * `Mould/Die cycling/Phases`; the temperature is converted to K.
       * Throws sphcast::InputError(@p file, @p parameter, ...) for a
       * malformed entry or a value out of range.
       */
      static CyclePhase
      parse(const std::string &entry,
            const std::string &file,
            const std::string &parameter);
    };

    /**
     * Everything parsed from `subsection Mould`: mesh, materials, boundaries,
     * time scheme, linear solver, probes, refinement and (stand-alone) the
     * cavity melt history and die cycling. SI units, temperatures in K.
     *
     * declare_parameters() and parse_parameters() handle the section; each
     * subsection's entries are declared beside the code that reads them,
     * and the materials (MouldMaterial), boundary conditions
     * (MouldBoundary) and cycle phases (CyclePhase) read their own parts.
     */
    struct MouldSettings
    {
      /// The input file (for error messages and relative mesh paths).
      std::string input_file;
      /// Space dimension, 2 or 3 (set by the caller from `Dimension`).
      int dim = 2;

      // --- mesh ---
      /// `file` (gmsh .msh) or `block` (generated block with a box cavity).
      std::string mesh_source = "block";
      /// The .msh file, resolved against the input file's folder.
      std::string mesh_file;
      /// Factor from mesh units to metres.
      double mesh_scale = 1.;
      /// Generated block: extent [m] per direction.
      std::array<double, 3> block_size = {{0.2, 0.1, 0.1}};
      /// Generated block: cells per direction.
      std::array<unsigned int, 3> block_cells = {{20, 10, 10}};
      /// Generated block: the cavity, lower and upper corner [m]; empty
      /// (lower == upper) means no cavity.
      std::array<double, 3> cavity_lower = {{0., 0., 0.}};
      std::array<double, 3> cavity_upper = {{0., 0., 0.}};
      /// Generated block: named boxes of another material (name, lower
      /// corner, upper corner [m]); cells whose centre lies inside get it.
      std::vector<std::pair<std::string, std::array<std::array<double, 3>, 2>>>
        material_boxes;
      /// Uniform refinements after reading or generating.
      unsigned int global_refinements = 0;

      // --- materials ---
      /// Mesh material name -> material.
      std::vector<std::pair<std::string, MouldMaterial>> materials;

      // --- boundaries ---
      /// Boundary conditions; boundaries nobody names are adiabatic.
      std::vector<MouldBoundary> boundaries;
      /// Names of the boundaries that touch the melt (coupling interface).
      std::vector<std::string> cavity_boundaries = {"cavity"};
      /// Whether the mould is coupled to an SPH melt (`sphcast run`): then
      /// every cavity boundary must be in the mesh and none may carry a
      /// `Boundary N` condition, since the coupling sets its flux.
      bool coupled = false;
      /// Stand-alone mode: the cavity condition (melt temperature history
      /// through the interfacial heat-transfer coefficient); type is
      /// melt_contact, or adiabatic when there is no cavity condition.
      MouldBoundary cavity_condition;

      // --- initial state ---
      /// Initial mould temperature [K].
      double initial_temperature = celsius_to_kelvin(20.);

      // --- discretisation and solvers ---
      /// Polynomial degree of the Lagrange elements (1 to 3).
      unsigned int fe_degree = 1;
      /// Heat-capacity matrix: lumped (nodal quadrature, the default) or
      /// consistent. Applies to the capacity term, the energy e(T) of the
      /// theta scheme and stored_energy() alike.
      MassMatrix mass_matrix = MassMatrix::lumped;
      /// Time scheme.
      TimeScheme time_scheme = TimeScheme::theta;
      /// Theta: 1 backward Euler, 0.5 Crank-Nicolson.
      double theta = 1.;
      /// Newton/Picard stop: largest temperature update [K].
      double nonlinear_tolerance = 1e-6;
      /// Newton/Picard iteration limit per step.
      unsigned int max_nonlinear_iterations = 30;
      /// ARKODE relative tolerance [-].
      double arkode_relative_tolerance = 1e-6;
      /// ARKODE absolute tolerance [K].
      double arkode_absolute_tolerance = 1e-4;
      /// ARKODE maximum order of the implicit Runge-Kutta tables.
      unsigned int arkode_maximum_order = 5;
      /// CG stop: residual relative to the right-hand side.
      double linear_tolerance = 1e-10;
      /// BoomerAMG strong threshold (0.25 in 2D, 0.5-0.6 in 3D is usual).
      double amg_strong_threshold = 0.5;

      // --- adaptive refinement (Kelly estimator) ---
      /// Refine adaptively during the run.
      bool adaptive_refinement = false;
      /// Steps between refinements.
      unsigned int refinement_interval = 10;
      /// Cell-count cap.
      unsigned int max_cells = 100000;
      /// Fraction of cells refined / coarsened each time.
      double refine_fraction  = 0.3;
      double coarsen_fraction = 0.03;
      /// Deepest refinement level above the initial mesh.
      unsigned int max_refinement_level = 2;

      // --- probes ---
      /// Thermocouples: name and position [m] (unused coordinates 0).
      std::vector<std::pair<std::string, std::array<double, 3>>> probes;

      // --- die cycling (stand-alone) ---
      /// Number of cycles; 0 switches cycling off.
      unsigned int n_cycles = 0;
      /// The phases of one cycle, in order.
      std::vector<CyclePhase> cycle_phases;

      /// Whether the mould fields are written (VTU) at the output interval.
      bool write_fields = true;

      /// Length of one die cycle [s] (sum of the phase durations).
      double
      cycle_period() const;

      /**
       * Declare `subsection Mould` and its subsections (@p prm positioned
       * at top level). @p standalone adds the stand-alone cavity
       * melt-temperature history and IHTC (`Mould/Cavity`) and die cycling
       * (`Mould/Die cycling`).
       */
      static void
      declare_parameters(dealii::ParameterHandler &prm, const bool standalone);

      /**
       * Read `subsection Mould` (@p prm positioned at top level, declared by
       * declare_parameters() with the same @p standalone) into this object
       * and validate it; temperatures are converted from °C to K. Throws
       * sphcast::InputError(@p file, "Mould/...", message, allowed).
       * Mesh-related checks (named groups present) happen when MouldSolver
       * reads the mesh. The dimension comes from the top-level `Dimension`
       * entry where it is declared (2 otherwise). Call it on a
       * default-constructed object.
       */
      void
      parse_parameters(dealii::ParameterHandler &prm,
                       const std::string        &file,
                       const bool                standalone);
    };

    /// MouldSettings::declare_parameters(), as a free function.
    void
    declare_mould_parameters(dealii::ParameterHandler &prm,
                             const bool                standalone);

    /// MouldSettings::parse_parameters() into a new MouldSettings.
    MouldSettings
    parse_mould_parameters(dealii::ParameterHandler &prm,
                           const std::string        &file,
                           const bool                standalone);
  } // namespace fem
} // namespace sphcast

#endif
