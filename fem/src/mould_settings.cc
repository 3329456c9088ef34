// `subsection Mould`: each subsection's entries are declared beside the
// code that reads and checks them; materials and boundary conditions read
// their own subsections (mould_material.cc, mould_boundary.cc).
#include "parameter_parsing.h"

#include <algorithm>
#include <cmath>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/patterns.h>
#include <filesystem>
#include <map>
#include <sphcast/common/input_error.h>
#include <sphcast/common/list_parsing.h>
#include <sphcast/common/units.h>
#include <sphcast/fem/mould_settings.h>
#include <stdexcept>

namespace sphcast
{
  namespace fem
  {
    namespace
    {
      using dealii::ParameterHandler;
      using dealii::Patterns::Anything;
      using dealii::Patterns::Bool;
      using dealii::Patterns::Double;
      using dealii::Patterns::Integer;
      using dealii::Patterns::Selection;
      using internal::parse_table;
      using list_parsing::split;
      using list_parsing::split_named;
      using list_parsing::to_numbers;
      using list_parsing::trim;

      constexpr unsigned int n_material_sections = 4;
      constexpr unsigned int n_boundary_sections = 8;

      /**
       * A point of @p dim comma-separated coordinates [m] (unused ones 0);
       * with @p allow_third a 2D point may carry a third value, ignored, so
       * that one default serves both dimensions.
       */
      std::array<double, 3>
      parse_point(const std::string &file,
                  const std::string &parameter,
                  const std::string &text,
                  const int          dim,
                  const bool         allow_third = false)
      {
        std::vector<double> v;
        try
          {
            v = to_numbers(text);
          }
        catch (const std::invalid_argument &e)
          {
            throw InputError(file,
                             parameter,
                             e.what(),
                             "comma-separated numbers");
          }
        if (static_cast<int>(v.size()) != dim &&
            !(allow_third && dim == 2 && v.size() == 3))
          throw InputError(file,
                           parameter,
                           "'" + text + "' has " + std::to_string(v.size()) +
                             " coordinates",
                           std::to_string(dim) + " numbers [m]");
        std::array<double, 3> p = {{0., 0., 0.}};
        for (int d = 0; d < dim; ++d)
          p[d] = v[d];
        return p;
      }


      // ----------------------------------------------------------------
      // the entries of `Mould` itself

      void
      declare_mould_entries(ParameterHandler &prm)
      {
        prm.declare_entry("Cavity boundaries",
                          "cavity",
                          Anything(),
                          "Comma-separated names of the boundaries that touch "
                          "the melt (the coupling interface).");
        prm.declare_entry("Finite element degree",
                          "1",
                          Integer(1, 3),
                          "Degree of the Lagrange elements.");
        prm.declare_entry(
          "Mass matrix",
          "Lumped",
          Selection("Lumped|Consistent"),
          "Heat-capacity (mass) matrix. `Lumped`: nodal Gauss-Lobatto "
          "quadrature (for degree 1 the cell vertices), a diagonal matrix with "
          "positive entries, so that a sudden surface heat load cannot make "
          "the temperature next to it undershoot on coarse cells; "
          "`Consistent`: Gauss quadrature, the full matrix, which undershoots "
          "there (tens of K on 2 mm cells) but is a little more accurate for "
          "smooth transients. The same quadrature integrates the energy e(T) "
          "of the theta scheme and the stored energy, so the energy ledger "
          "closes to solver tolerance either way.");
        prm.declare_entry("Initial temperature",
                          "20",
                          Double(-zero_celsius_in_kelvin),
                          "Initial mould temperature [°C].");
        prm.declare_entry("Probes",
                          "",
                          Anything(),
                          "Thermocouples `name: x, y[, z]; name: ...` [m].");
        prm.declare_entry("Write fields",
                          "true",
                          Bool(),
                          "Write the temperature field (VTU) at the output "
                          "interval.");
      }



      /// The entries of `Mould` itself, @p prm inside it; @p p is "Mould/".
      void
      parse_mould_entries(ParameterHandler  &prm,
                          const std::string &p,
                          MouldSettings     &s)
      {
        const std::string &file = s.input_file;
        s.cavity_boundaries.clear();
        for (const auto &name : split(prm.get("Cavity boundaries"), ','))
          if (!name.empty())
            s.cavity_boundaries.push_back(name);
        s.fe_degree   = prm.get_integer("Finite element degree");
        s.mass_matrix = prm.get("Mass matrix") == "Consistent" ?
                          MassMatrix::consistent :
                          MassMatrix::lumped;
        s.initial_temperature =
          celsius_to_kelvin(prm.get_double("Initial temperature"));
        s.write_fields = prm.get_bool("Write fields");

        const std::string probes = trim(prm.get("Probes"));
        if (!probes.empty())
          for (const auto &entry : split(probes, ';'))
            {
              if (entry.empty())
                continue;
              std::pair<std::string, std::string> named;
              try
                {
                  named = split_named(entry);
                }
              catch (const std::invalid_argument &e)
                {
                  throw InputError(file,
                                   p + "Probes",
                                   e.what(),
                                   "name: x, y[, z]; ...");
                }
              for (const auto &other : s.probes)
                if (other.first == named.first)
                  throw InputError(file,
                                   p + "Probes",
                                   "probe '" + named.first + "' appears twice");
              s.probes.emplace_back(
                named.first,
                parse_point(file, p + "Probes", named.second, s.dim));
            }
      }


      // ----------------------------------------------------------------
      // Mould/Mesh

      void
      declare_mesh_parameters(ParameterHandler &prm)
      {
        prm.enter_subsection("Mesh");
        {
          prm.declare_entry("Source",
                            "block",
                            Selection("block|file"),
                            "`file`: a gmsh .msh whose physical names are "
                            "the material and boundary names; `block`: a "
                            "generated block with boundaries left, right, "
                            "bottom, top (, front, back), outer (all six) and "
                            "cavity, material `mould`.");
          prm.declare_entry("File",
                            "",
                            Anything(),
                            "gmsh .msh file (relative to the input file).");
          prm.declare_entry("Scale",
                            "1",
                            Double(0.),
                            "Mesh length unit in metres (0.001 for mm).");
          prm.declare_entry(
            "Block size",
            "0.2, 0.1, 0.1",
            Anything(),
            "Generated block: extent per direction [m] (a third value is "
            "ignored in 2D).");
          prm.declare_entry(
            "Block cells",
            "20, 10, 10",
            Anything(),
            "Generated block: cells per direction (a third value is "
            "ignored in 2D).");
          prm.declare_entry("Cavity",
                            "",
                            Anything(),
                            "Generated block: cavity box, lower corner then "
                            "upper corner [m] (2 dim numbers); empty: none.");
          prm.declare_entry("Material boxes",
                            "",
                            Anything(),
                            "Generated block: `name: lower corner, upper "
                            "corner; ...` [m]; cells centred inside get "
                            "material `name`.");
          prm.declare_entry("Global refinements",
                            "0",
                            Integer(0, 12),
                            "Uniform refinements of the mesh.");
        }
        prm.leave_subsection();
      }



      /// The generated block's extent and cells, @p prm inside `Mesh`.
      void
      parse_block_size(ParameterHandler  &prm,
                       const std::string &q,
                       MouldSettings     &s)
      {
        const std::string &file = s.input_file;
        const int          dim  = s.dim;
        const auto         size =
          parse_point(file, q + "Block size", prm.get("Block size"), dim, true);
        std::vector<double> cells;
        try
          {
            cells = to_numbers(prm.get("Block cells"));
          }
        catch (const std::invalid_argument &e)
          {
            throw InputError(file,
                             q + "Block cells",
                             e.what(),
                             "positive integers");
          }
        if (static_cast<int>(cells.size()) != dim &&
            !(dim == 2 && cells.size() == 3))
          throw InputError(file,
                           q + "Block cells",
                           "needs one count per direction",
                           std::to_string(dim) + " positive integers");
        for (int d = 0; d < dim; ++d)
          {
            if (!(size[d] > 0.))
              throw InputError(file,
                               q + "Block size",
                               "extents must be positive",
                               "> 0");
            if (cells[d] < 1 || cells[d] != std::floor(cells[d]))
              throw InputError(file,
                               q + "Block cells",
                               "counts must be positive integers",
                               ">= 1");
            s.block_size[d]  = size[d];
            s.block_cells[d] = static_cast<unsigned int>(cells[d]);
          }
      }



      /// The generated block's cavity box, @p prm inside `Mesh`.
      void
      parse_block_cavity(ParameterHandler  &prm,
                         const std::string &q,
                         MouldSettings     &s)
      {
        const std::string &file   = s.input_file;
        const int          dim    = s.dim;
        const std::string  cavity = trim(prm.get("Cavity"));
        if (cavity.empty())
          return;
        std::vector<double> c;
        try
          {
            c = to_numbers(cavity);
          }
        catch (const std::invalid_argument &e)
          {
            throw InputError(file, q + "Cavity", e.what(), "2 dim numbers [m]");
          }
        if (static_cast<int>(c.size()) != 2 * dim)
          throw InputError(file,
                           q + "Cavity",
                           "needs lower and upper corner",
                           std::to_string(2 * dim) + " numbers [m]");
        for (int d = 0; d < dim; ++d)
          {
            s.cavity_lower[d] = c[d];
            s.cavity_upper[d] = c[dim + d];
            if (!(c[d] < c[dim + d]) || c[d] < 0. ||
                c[dim + d] > s.block_size[d])
              throw InputError(file,
                               q + "Cavity",
                               "the cavity must be a non-empty box "
                               "inside the block",
                               "0 <= lower < upper <= Block size");
          }
      }



      /// The generated block's material boxes, @p prm inside `Mesh`.
      void
      parse_block_material_boxes(ParameterHandler  &prm,
                                 const std::string &q,
                                 MouldSettings     &s)
      {
        const std::string &file  = s.input_file;
        const int          dim   = s.dim;
        const std::string  boxes = trim(prm.get("Material boxes"));
        if (boxes.empty())
          return;
        for (const auto &entry : split(boxes, ';'))
          {
            if (entry.empty())
              continue;
            std::pair<std::string, std::string> named;
            std::vector<double>                 c;
            try
              {
                named = split_named(entry);
                c     = to_numbers(named.second);
              }
            catch (const std::invalid_argument &e)
              {
                throw InputError(file,
                                 q + "Material boxes",
                                 e.what(),
                                 "name: lower corner, upper corner; ...");
              }
            if (static_cast<int>(c.size()) != 2 * dim)
              throw InputError(file,
                               q + "Material boxes",
                               "box '" + named.first +
                                 "' needs lower and upper corner",
                               std::to_string(2 * dim) + " numbers [m]");
            std::array<std::array<double, 3>, 2> box = {
              {{{0., 0., 0.}}, {{0., 0., 0.}}}};
            for (int d = 0; d < dim; ++d)
              {
                box[0][d] = c[d];
                box[1][d] = c[dim + d];
              }
            s.material_boxes.emplace_back(named.first, box);
          }
      }



      /// `Mould/Mesh`, @p prm inside `Mould`; @p p is "Mould/".
      void
      parse_mesh_parameters(ParameterHandler  &prm,
                            const std::string &p,
                            MouldSettings     &s)
      {
        const std::string &file = s.input_file;
        prm.enter_subsection("Mesh");
        const std::string q = p + "Mesh/";
        s.mesh_source       = prm.get("Source");
        s.mesh_scale        = prm.get_double("Scale");
        if (!(s.mesh_scale > 0.))
          throw InputError(file, q + "Scale", "must be positive", "> 0");
        s.global_refinements = prm.get_integer("Global refinements");
        if (s.mesh_source == "file")
          {
            const std::string f = trim(prm.get("File"));
            if (f.empty())
              throw InputError(file,
                               q + "File",
                               "Source = file needs a mesh file",
                               "a gmsh .msh file");
            namespace fs = std::filesystem;
            fs::path path(f);
            if (path.is_relative())
              path = fs::path(file).parent_path() / path;
            s.mesh_file = path.lexically_normal().string();
          }
        else
          {
            parse_block_size(prm, q, s);
            parse_block_cavity(prm, q, s);
            parse_block_material_boxes(prm, q, s);
          }
        prm.leave_subsection();
      }


      // ----------------------------------------------------------------
      // Mould/Materials and Mould/Material N

      void
      declare_material_parameters(ParameterHandler &prm)
      {
        prm.enter_subsection("Materials");
        prm.declare_entry("Assignment",
                          "mould: silica_sand",
                          Anything(),
                          "`mesh material name: material, ...`; materials "
                          "come from the library (" +
                            mould_material_library_names() +
                            ") or from a `Material N` subsection.");
        prm.leave_subsection();

        for (unsigned int i = 1; i <= n_material_sections; ++i)
          {
            prm.enter_subsection("Material " + std::to_string(i));
            MouldMaterial::declare_parameters(prm);
            prm.leave_subsection();
          }
      }



      /// The library, then the `Material N` sections on top of it, then
      /// `Materials/Assignment`; @p prm inside `Mould`, @p p is "Mould/".
      void
      parse_material_parameters(ParameterHandler  &prm,
                                const std::string &p,
                                MouldSettings     &s)
      {
        const std::string                   &file  = s.input_file;
        std::map<std::string, MouldMaterial> known = mould_material_library();
        for (unsigned int i = 1; i <= n_material_sections; ++i)
          {
            const std::string section = "Material " + std::to_string(i);
            prm.enter_subsection(section);
            MouldMaterial m;
            if (m.parse_parameters(prm, file, p + section, known))
              known[m.name] = m;
            prm.leave_subsection();
          }

        prm.enter_subsection("Materials");
        const std::string q          = p + "Materials/Assignment";
        const std::string assignment = trim(prm.get("Assignment"));
        for (const auto &entry : split(assignment, ','))
          {
            if (entry.empty())
              continue;
            std::pair<std::string, std::string> named;
            try
              {
                named = split_named(entry);
              }
            catch (const std::invalid_argument &e)
              {
                throw InputError(file, q, e.what(), "mesh name: material, ...");
              }
            if (known.count(named.second) == 0)
              {
                std::string names;
                for (const auto &m : known)
                  names += (names.empty() ? "" : ", ") + m.first;
                throw InputError(file,
                                 q,
                                 "unknown material '" + named.second + "'",
                                 names);
              }
            for (const auto &other : s.materials)
              if (other.first == named.first)
                throw InputError(file,
                                 q,
                                 "'" + named.first + "' is assigned twice");
            s.materials.emplace_back(named.first, known.at(named.second));
          }
        if (s.materials.empty())
          throw InputError(file,
                           q,
                           "no material assigned",
                           "mesh name: material, ...");
        prm.leave_subsection();
      }


      // ----------------------------------------------------------------
      // Mould/Boundary N

      void
      declare_boundary_parameters(ParameterHandler &prm)
      {
        for (unsigned int i = 1; i <= n_boundary_sections; ++i)
          {
            prm.enter_subsection("Boundary " + std::to_string(i));
            MouldBoundary::declare_parameters(prm);
            prm.leave_subsection();
          }
      }



      /// The `Boundary N` sections, each boundary named at most once and
      /// no cavity boundary among them; @p prm inside `Mould`.
      void
      parse_boundary_parameters(ParameterHandler  &prm,
                                const std::string &p,
                                MouldSettings     &s)
      {
        const std::string       &file = s.input_file;
        std::vector<std::string> named_boundaries;
        for (unsigned int i = 1; i <= n_boundary_sections; ++i)
          {
            const std::string section = "Boundary " + std::to_string(i);
            const std::string q       = p + section + "/";
            prm.enter_subsection(section);
            MouldBoundary b;
            b.parse_parameters(prm, file, p + section);
            for (const auto &n : b.names)
              {
                if (std::find(named_boundaries.begin(),
                              named_boundaries.end(),
                              n) != named_boundaries.end())
                  throw InputError(file,
                                   q + "Name",
                                   "boundary '" + n +
                                     "' already has a condition");
                // Stand-alone, the cavity's condition is Mould/Cavity;
                // coupled, the coupling's flux: either way not this one.
                if (std::find(s.cavity_boundaries.begin(),
                              s.cavity_boundaries.end(),
                              n) != s.cavity_boundaries.end())
                  throw InputError(
                    file,
                    q + "Name",
                    "'" + n +
                      "' is a cavity boundary; its condition is Mould/Cavity (or the coupling)");
                named_boundaries.push_back(n);
              }
            if (!b.names.empty())
              s.boundaries.push_back(b);
            prm.leave_subsection();
          }
      }


      // ----------------------------------------------------------------
      // Mould/Time integration, Mould/Linear solver

      void
      declare_solver_parameters(ParameterHandler &prm)
      {
        prm.enter_subsection("Time integration");
        {
          prm.declare_entry("Scheme",
                            "theta",
                            Selection("theta|arkode"),
                            "theta: one-step theta scheme; arkode: SUNDIALS "
                            "ARKODE adaptive implicit Runge-Kutta.");
          prm.declare_entry("Theta",
                            "1",
                            Double(0.5, 1.),
                            "1: backward Euler, 0.5: Crank-Nicolson.");
          prm.declare_entry("Nonlinear tolerance",
                            "1e-6",
                            Double(0.),
                            "Newton/Picard stop: largest update [K].");
          prm.declare_entry("Max nonlinear iterations",
                            "30",
                            Integer(1, 1000),
                            "Largest number of Newton/Picard iterations per "
                            "step [-]; more stops the run with an error.");
          prm.declare_entry("ARKODE relative tolerance",
                            "1e-6",
                            Double(0.),
                            "Relative local error tolerance of ARKODE [-].");
          prm.declare_entry("ARKODE absolute tolerance",
                            "1e-4",
                            Double(0.),
                            "Absolute local error tolerance of ARKODE [K].");
          prm.declare_entry("ARKODE maximum order",
                            "3",
                            Integer(2, 5),
                            "Highest order of ARKODE's implicit "
                            "Runge-Kutta methods [-].");
        }
        prm.leave_subsection();

        prm.enter_subsection("Linear solver");
        prm.declare_entry("Tolerance",
                          "1e-10",
                          Double(0., 1.),
                          "CG stop: residual relative to the right-hand side.");
        prm.declare_entry("AMG strong threshold",
                          "0.5",
                          Double(0., 1.),
                          "BoomerAMG strong threshold.");
        prm.leave_subsection();
      }



      /// `Time integration` and `Linear solver`, @p prm inside `Mould`.
      void
      parse_solver_parameters(ParameterHandler  &prm,
                              const std::string &p,
                              MouldSettings     &s)
      {
        const std::string &file = s.input_file;
        prm.enter_subsection("Time integration");
        s.time_scheme = prm.get("Scheme") == "arkode" ? TimeScheme::arkode :
                                                        TimeScheme::theta;
        s.theta       = prm.get_double("Theta");
        s.nonlinear_tolerance = prm.get_double("Nonlinear tolerance");
        s.max_nonlinear_iterations =
          prm.get_integer("Max nonlinear iterations");
        s.arkode_relative_tolerance =
          prm.get_double("ARKODE relative tolerance");
        s.arkode_absolute_tolerance =
          prm.get_double("ARKODE absolute tolerance");
        s.arkode_maximum_order = prm.get_integer("ARKODE maximum order");
        if (!(s.nonlinear_tolerance > 0.))
          throw InputError(file,
                           p + "Time integration/Nonlinear tolerance",
                           "must be positive",
                           "> 0 [K]");
        if (s.time_scheme == TimeScheme::arkode &&
            !(s.arkode_relative_tolerance > 0. ||
              s.arkode_absolute_tolerance > 0.))
          throw InputError(file,
                           p + "Time integration/ARKODE relative tolerance",
                           "ARKODE needs a positive tolerance",
                           "> 0");
        prm.leave_subsection();

        prm.enter_subsection("Linear solver");
        s.linear_tolerance     = prm.get_double("Tolerance");
        s.amg_strong_threshold = prm.get_double("AMG strong threshold");
        if (!(s.linear_tolerance > 0.))
          throw InputError(file,
                           p + "Linear solver/Tolerance",
                           "must be positive",
                           "0 < tol < 1");
        prm.leave_subsection();
      }


      // ----------------------------------------------------------------
      // Mould/Refinement

      void
      declare_refinement_parameters(ParameterHandler &prm)
      {
        prm.enter_subsection("Refinement");
        prm.declare_entry("Adaptive", "false", Bool(), "Kelly refinement.");
        prm.declare_entry("Interval", "10", Integer(1), "Steps between them.");
        prm.declare_entry("Max cells", "100000", Integer(1), "Cell cap.");
        prm.declare_entry("Refine fraction",
                          "0.3",
                          Double(0., 1.),
                          "Share of cells with the largest Kelly indicator "
                          "refined at each adaptation [-].");
        prm.declare_entry("Coarsen fraction",
                          "0.03",
                          Double(0., 1.),
                          "Share of cells with the smallest Kelly indicator "
                          "coarsened at each adaptation [-].");
        prm.declare_entry("Max level",
                          "2",
                          Integer(0, 10),
                          "Levels above the initial mesh.");
        prm.leave_subsection();
      }



      /// `Refinement`, @p prm inside `Mould`.
      void
      parse_refinement_parameters(ParameterHandler  &prm,
                                  const std::string &p,
                                  MouldSettings     &s)
      {
        prm.enter_subsection("Refinement");
        s.adaptive_refinement  = prm.get_bool("Adaptive");
        s.refinement_interval  = prm.get_integer("Interval");
        s.max_cells            = prm.get_integer("Max cells");
        s.refine_fraction      = prm.get_double("Refine fraction");
        s.coarsen_fraction     = prm.get_double("Coarsen fraction");
        s.max_refinement_level = prm.get_integer("Max level");
        if (s.refine_fraction + s.coarsen_fraction > 1.)
          throw InputError(s.input_file,
                           p + "Refinement/Refine fraction",
                           "refine and coarsen fractions add up to more than 1",
                           "sum <= 1");
        prm.leave_subsection();
      }


      // ----------------------------------------------------------------
      // Mould/Cavity and Mould/Die cycling (stand-alone)

      void
      declare_standalone_parameters(ParameterHandler &prm)
      {
        prm.enter_subsection("Cavity");
        MouldBoundary::declare_cavity_parameters(prm);
        prm.leave_subsection();

        prm.enter_subsection("Die cycling");
        prm.declare_entry("Number of cycles",
                          "0",
                          Integer(0),
                          "0: off. Otherwise the cavity follows the "
                          "phases below, repeated.");
        prm.declare_entry(
          "Phases",
          "",
          Anything(),
          "`name: duration [s], h [W/(m^2 K)], T [°C]; ...`, e.g. `fill: "
          "0.5, 20000, 680; solidification: 10, 5000, 600; open: 5, 20, 40; "
          "spray: 2, 2000, 30; closed: 3, 10, 150`.");
        prm.leave_subsection();
      }



      /// `Cavity` and `Die cycling`, @p prm inside `Mould`.
      void
      parse_standalone_parameters(ParameterHandler  &prm,
                                  const std::string &p,
                                  MouldSettings     &s)
      {
        const std::string &file = s.input_file;
        prm.enter_subsection("Cavity");
        s.cavity_condition.parse_cavity_parameters(prm, file, p + "Cavity");
        prm.leave_subsection();

        prm.enter_subsection("Die cycling");
        s.n_cycles               = prm.get_integer("Number of cycles");
        const std::string q      = p + "Die cycling/Phases";
        const std::string phases = trim(prm.get("Phases"));
        for (const auto &entry : split(phases, ';'))
          if (!entry.empty())
            s.cycle_phases.push_back(CyclePhase::parse(entry, file, q));
        if (s.n_cycles > 0 && s.cycle_phases.empty())
          throw InputError(file,
                           q,
                           "die cycling needs at least one phase",
                           "name: duration, h, T; ...");
        prm.leave_subsection();
      }
    } // namespace



    CyclePhase
    CyclePhase::parse(const std::string &entry,
                      const std::string &file,
                      const std::string &parameter)
    {
      std::pair<std::string, std::string> named;
      std::vector<double>                 v;
      try
        {
          named = split_named(entry);
          v     = to_numbers(named.second);
        }
      catch (const std::invalid_argument &e)
        {
          throw InputError(file,
                           parameter,
                           e.what(),
                           "name: duration, h, T; ...");
        }
      if (v.size() != 3 || !(v[0] > 0.) || v[1] < 0. ||
          v[2] <= -zero_celsius_in_kelvin)
        throw InputError(
          file,
          parameter,
          "phase '" + named.first +
            "' needs duration > 0 [s], h >= 0 [W/(m^2 K)], T [°C]",
          "name: duration, h, T; ...");
      CyclePhase phase;
      phase.name                      = named.first;
      phase.duration                  = v[0];
      phase.heat_transfer_coefficient = v[1];
      phase.temperature               = celsius_to_kelvin(v[2]);
      return phase;
    }



    double
    MouldSettings::cycle_period() const
    {
      double p = 0.;
      for (const auto &phase : cycle_phases)
        p += phase.duration;
      return p;
    }



    void
    MouldSettings::declare_parameters(ParameterHandler &prm,
                                      const bool        standalone)
    {
      prm.enter_subsection("Mould");
      {
        declare_mould_entries(prm);
        declare_mesh_parameters(prm);
        declare_material_parameters(prm);
        declare_boundary_parameters(prm);
        declare_solver_parameters(prm);
        declare_refinement_parameters(prm);
        if (standalone)
          declare_standalone_parameters(prm);
      }
      prm.leave_subsection();
    }



    void
    MouldSettings::parse_parameters(ParameterHandler  &prm,
                                    const std::string &file,
                                    const bool         standalone)
    {
      input_file = file;
      coupled    = !standalone;
      try
        {
          dim = prm.get_integer("Dimension");
        }
      catch (...)
        {
          dim = 2;
        }
      if (dim != 2 && dim != 3)
        throw InputError(file,
                         "Dimension",
                         "the mould solver runs in 2 or 3 dimensions",
                         "2, 3");

      prm.enter_subsection("Mould");
      const std::string p = "Mould/";
      parse_mould_entries(prm, p, *this);
      parse_mesh_parameters(prm, p, *this);
      parse_material_parameters(prm, p, *this);
      parse_boundary_parameters(prm, p, *this);
      parse_solver_parameters(prm, p, *this);
      parse_refinement_parameters(prm, p, *this);
      cavity_condition.parameter_path = p + "Cavity";
      cavity_condition.names          = cavity_boundaries;
      if (standalone)
        parse_standalone_parameters(prm, p, *this);
      prm.leave_subsection();
    }



    void
    declare_mould_parameters(ParameterHandler &prm, const bool standalone)
    {
      MouldSettings::declare_parameters(prm, standalone);
    }



    MouldSettings
    parse_mould_parameters(ParameterHandler  &prm,
                           const std::string &file,
                           const bool         standalone)
    {
      MouldSettings s;
      s.parse_parameters(prm, file, standalone);
      return s;
    }
  } // namespace fem
} // namespace sphcast
