// Parameters of the mould solver: tables, the material library, declaration
// and validated parsing of `subsection Mould`.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/patterns.h>
#include <filesystem>
#include <sphcast/common/input_error.h>
#include <sphcast/fem/mould_material.h>
#include <sphcast/fem/mould_settings.h>
#include <sphcast/fem/piecewise_linear.h>
#include <sstream>
#include <stdexcept>

namespace sphcast
{
  namespace fem
  {
    namespace
    {
      constexpr double       celsius             = 273.15;
      constexpr unsigned int n_material_sections = 4;
      constexpr unsigned int n_boundary_sections = 8;

      std::string
      trim(const std::string &s)
      {
        const auto b = s.find_first_not_of(" \t\r\n");
        if (b == std::string::npos)
          return "";
        const auto e = s.find_last_not_of(" \t\r\n");
        return s.substr(b, e - b + 1);
      }

      std::vector<std::string>
      split(const std::string &s, const char delimiter)
      {
        std::vector<std::string> parts;
        std::string              part;
        std::istringstream       in(s);
        while (std::getline(in, part, delimiter))
          parts.push_back(trim(part));
        if (!s.empty() && s.back() == delimiter)
          parts.emplace_back();
        return parts;
      }

      /// Strict number parsing: the whole token must be a finite number.
      double
      to_double(const std::string &token)
      {
        const std::string t   = trim(token);
        char             *end = nullptr;
        const double      v   = std::strtod(t.c_str(), &end);
        if (t.empty() || end != t.c_str() + t.size() || !std::isfinite(v))
          throw std::invalid_argument("'" + t + "' is not a number");
        return v;
      }

      std::vector<double>
      to_doubles(const std::string &text)
      {
        std::vector<double> v;
        if (trim(text).empty())
          return v;
        for (const auto &p : split(text, ','))
          v.push_back(to_double(p));
        return v;
      }

      /// `name: rest` -> (name, rest); throws if there is no colon.
      std::pair<std::string, std::string>
      split_named(const std::string &entry)
      {
        const auto colon = entry.find(':');
        if (colon == std::string::npos)
          throw std::invalid_argument("'" + entry + "' lacks 'name:'");
        const std::string name = trim(entry.substr(0, colon));
        if (name.empty())
          throw std::invalid_argument("'" + entry + "' has an empty name");
        return {name, trim(entry.substr(colon + 1))};
      }

      MouldMaterial
      make_material(const std::string     &name,
                    const double           density,
                    const PiecewiseLinear &k,
                    const PiecewiseLinear &cp)
      {
        MouldMaterial m;
        m.name          = name;
        m.density       = density;
        m.conductivity  = k;
        m.specific_heat = cp;
        return m;
      }

      /// Parse a table and check its values against a lower bound.
      PiecewiseLinear
      parse_table(const std::string &file,
                  const std::string &parameter,
                  const std::string &text,
                  const double       x_offset,
                  const double       y_offset,
                  const double       lower_bound,
                  const bool         bound_is_strict,
                  const std::string &allowed)
      {
        PiecewiseLinear f;
        try
          {
            f = PiecewiseLinear::parse(text, x_offset, y_offset);
          }
        catch (const std::invalid_argument &e)
          {
            throw InputError(file, parameter, e.what(), allowed);
          }
        const double m = f.min_value();
        if (m < lower_bound || (bound_is_strict && m == lower_bound))
          throw InputError(file,
                           parameter,
                           "value out of range in '" + text + "'",
                           allowed);
        return f;
      }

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
            v = to_doubles(text);
          }
        catch (const std::invalid_argument &e)
          {
            throw InputError(file,
                             parameter,
                             e.what(),
                             "comma-separated numbers");
          }
        // Block extents may keep a third value in 2D (ignored), so that one
        // default serves both dimensions.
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

      std::string
      library_names()
      {
        std::string s;
        for (const auto &m : mould_material_library())
          s += (s.empty() ? "" : ", ") + m.first;
        return s;
      }
    } // namespace


    // ------------------------------------------------------------------
    // PiecewiseLinear

    PiecewiseLinear::PiecewiseLinear(const double value)
      : xs{0.}
      , ys{value}
      , cumulative{0.}
    {}



    PiecewiseLinear::PiecewiseLinear(const std::vector<double> &x,
                                     const std::vector<double> &y)
      : xs(x)
      , ys(y)
    {
      if (x.empty() || x.size() != y.size())
        throw std::invalid_argument(
          "a table needs as many values as abscissae");
      for (std::size_t i = 1; i < x.size(); ++i)
        if (!(x[i] > x[i - 1]))
          throw std::invalid_argument("table abscissae must increase strictly");
      cumulative.resize(xs.size(), 0.);
      for (std::size_t i = 1; i < xs.size(); ++i)
        cumulative[i] =
          cumulative[i - 1] + 0.5 * (ys[i] + ys[i - 1]) * (xs[i] - xs[i - 1]);
    }



    PiecewiseLinear
    PiecewiseLinear::parse(const std::string &text,
                           const double       x_offset,
                           const double       y_offset)
    {
      const std::string t = trim(text);
      if (t.empty())
        throw std::invalid_argument("empty value");
      if (t.find(':') == std::string::npos)
        return PiecewiseLinear(to_double(t) + y_offset);
      std::vector<double> x, y;
      for (const auto &entry : split(t, ','))
        {
          const auto colon = entry.find(':');
          if (colon == std::string::npos)
            throw std::invalid_argument("table entry '" + entry +
                                        "' is not 'x: value'");
          x.push_back(to_double(entry.substr(0, colon)) + x_offset);
          y.push_back(to_double(entry.substr(colon + 1)) + y_offset);
        }
      return PiecewiseLinear(x, y);
    }



    double
    PiecewiseLinear::value(const double x) const
    {
      if (x <= xs.front())
        return ys.front();
      if (x >= xs.back())
        return ys.back();
      const auto   i = std::upper_bound(xs.begin(), xs.end(), x) - xs.begin();
      const double s = (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
      return ys[i - 1] + s * (ys[i] - ys[i - 1]);
    }



    double
    PiecewiseLinear::slope(const double x) const
    {
      if (xs.size() < 2 || x < xs.front() || x >= xs.back())
        return 0.;
      const auto i = std::upper_bound(xs.begin(), xs.end(), x) - xs.begin();
      return (ys[i] - ys[i - 1]) / (xs[i] - xs[i - 1]);
    }



    double
    PiecewiseLinear::primitive(const double x) const
    {
      if (x <= xs.front())
        return ys.front() * (x - xs.front());
      if (x >= xs.back())
        return cumulative.back() + ys.back() * (x - xs.back());
      const auto   i  = std::upper_bound(xs.begin(), xs.end(), x) - xs.begin();
      const double dx = x - xs[i - 1];
      const double v  = value(x);
      return cumulative[i - 1] + 0.5 * (ys[i - 1] + v) * dx;
    }



    double
    PiecewiseLinear::integral(const double a, const double b) const
    {
      // Both ends on one linear piece (or both beyond the same end of the
      // table): the trapezoid is exact and keeps the digits of a short
      // interval, which the difference of two primitives of the size of the
      // whole integral from the table's start would lose.
      const auto piece = [this](const double x) {
        return std::upper_bound(xs.begin(), xs.end(), x) - xs.begin();
      };
      if (piece(a) == piece(b))
        return 0.5 * (value(a) + value(b)) * (b - a);
      return primitive(b) - primitive(a);
    }



    bool
    PiecewiseLinear::is_constant() const
    {
      return std::all_of(ys.begin(), ys.end(), [&](const double v) {
        return v == ys.front();
      });
    }



    double
    PiecewiseLinear::min_value() const
    {
      return *std::min_element(ys.begin(), ys.end());
    }


    // ------------------------------------------------------------------
    // materials

    std::map<std::string, MouldMaterial>
    mould_material_library()
    {
      std::map<std::string, MouldMaterial> lib;
      // DESIGN.md §4: k = 0.65 - 2.5e-4 T, c_p = 900 + 0.25 T (T in °C),
      // exact as a two-point table over the range they are meant for.
      lib["silica_sand"] =
        make_material("silica_sand",
                      1600.,
                      PiecewiseLinear({celsius, celsius + 1500.},
                                      {0.65, 0.65 - 2.5e-4 * 1500.}),
                      PiecewiseLinear({celsius, celsius + 1500.},
                                      {900., 900. + 0.25 * 1500.}));
      // DESIGN.md §4 gives k = 25-29 W/mK; the middle of that range.
      lib["h13_steel"]   = make_material("h13_steel", 7800., 27., 460.);
      lib["copper"]      = make_material("copper", 8900., 390., 385.);
      lib["a356_solid"]  = make_material("a356_solid", 2680., 167., 963.);
      lib["a356_liquid"] = make_material("a356_liquid", 2400., 90., 1100.);
      lib["water"]       = make_material("water", 1000., 0.6, 4180.);
      return lib;
    }


    // ------------------------------------------------------------------
    // settings

    std::string
    boundary_type_name(const BoundaryType type)
    {
      switch (type)
        {
          case BoundaryType::adiabatic:
            return "adiabatic";
          case BoundaryType::temperature:
            return "temperature";
          case BoundaryType::heat_flux:
            return "heat flux";
          case BoundaryType::convection:
            return "convection";
          case BoundaryType::radiation:
            return "radiation";
          case BoundaryType::cooling_channel:
            return "cooling channel";
          case BoundaryType::melt_contact:
            return "melt contact";
        }
      return "";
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
    declare_mould_parameters(dealii::ParameterHandler &prm,
                             const bool                standalone)
    {
      using dealii::Patterns::Anything;
      using dealii::Patterns::Bool;
      using dealii::Patterns::Double;
      using dealii::Patterns::Integer;
      using dealii::Patterns::Selection;

      prm.enter_subsection("Mould");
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
                          Double(-273.15),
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

        prm.enter_subsection("Materials");
        prm.declare_entry("Assignment",
                          "mould: silica_sand",
                          Anything(),
                          "`mesh material name: material, ...`; materials "
                          "come from the library (" +
                            library_names() +
                            ") or from a `Material N` subsection.");
        prm.leave_subsection();

        for (unsigned int i = 1; i <= n_material_sections; ++i)
          {
            prm.enter_subsection("Material " + std::to_string(i));
            prm.declare_entry("Name",
                              "",
                              Anything(),
                              "Name of a user material; a library name "
                              "overrides that library entry.");
            prm.declare_entry("Base",
                              "",
                              Anything(),
                              "Library material whose values fill the "
                              "entries left empty.");
            prm.declare_entry("Density",
                              "",
                              Anything(),
                              "Density [kg/m^3]; empty: the base material's.");
            prm.declare_entry("Thermal conductivity",
                              "",
                              Anything(),
                              "[W/(m K)], a number or `T[°C]: k, ...`.");
            prm.declare_entry("Specific heat",
                              "",
                              Anything(),
                              "[J/(kg K)], a number or `T[°C]: c_p, ...`.");
            prm.leave_subsection();
          }

        for (unsigned int i = 1; i <= n_boundary_sections; ++i)
          {
            prm.enter_subsection("Boundary " + std::to_string(i));
            prm.declare_entry("Name",
                              "",
                              Anything(),
                              "Comma-separated boundary names; empty: unused.");
            prm.declare_entry(
              "Type",
              "adiabatic",
              Selection("adiabatic|temperature|heat flux|convection|"
                        "radiation|cooling channel"),
              "temperature: T prescribed; heat flux: q into the mould; "
              "convection/cooling channel: h (T - T_inf), plus radiation when "
              "Emissivity > 0; radiation: eps sigma (T^4 - T_inf^4).");
            prm.declare_entry("Temperature",
                              "20",
                              Anything(),
                              "Prescribed/ambient/coolant temperature [°C], a "
                              "number or `t[s]: T[°C], ...`.");
            prm.declare_entry("Heat flux",
                              "0",
                              Anything(),
                              "Heat flux into the mould [W/m^2], a number or "
                              "`t[s]: q, ...`.");
            prm.declare_entry("Heat transfer coefficient",
                              "10",
                              Anything(),
                              "[W/(m^2 K)], a number or `t[s]: h, ...`.");
            prm.declare_entry("Emissivity", "0", Double(0., 1.), "[-]");
            prm.leave_subsection();
          }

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

        if (standalone)
          {
            prm.enter_subsection("Cavity");
            prm.declare_entry("Melt temperature",
                              "",
                              Anything(),
                              "Melt temperature history in the cavity [°C], a "
                              "number or `t[s]: T[°C], ...`; empty: adiabatic "
                              "cavity.");
            prm.declare_entry("Interfacial heat transfer coefficient",
                              "5000",
                              Anything(),
                              "IHTC between melt and mould [W/(m^2 K)], a "
                              "number or `t[s]: h, ...`.");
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
      }
      prm.leave_subsection();
    }



    MouldSettings
    parse_mould_parameters(dealii::ParameterHandler &prm,
                           const std::string        &file,
                           const bool                standalone)
    {
      MouldSettings s;
      s.input_file = file;
      try
        {
          s.dim = prm.get_integer("Dimension");
        }
      catch (...)
        {
          s.dim = 2;
        }
      if (s.dim != 2 && s.dim != 3)
        throw InputError(file,
                         "Dimension",
                         "the mould solver runs in 2 or 3 dimensions",
                         "2, 3");
      const int dim = s.dim;

      prm.enter_subsection("Mould");
      const std::string p = "Mould/";

      s.cavity_boundaries.clear();
      for (const auto &name : split(prm.get("Cavity boundaries"), ','))
        if (!name.empty())
          s.cavity_boundaries.push_back(name);
      s.fe_degree           = prm.get_integer("Finite element degree");
      s.mass_matrix         = prm.get("Mass matrix") == "Consistent" ?
                                MassMatrix::consistent :
                                MassMatrix::lumped;
      s.initial_temperature = prm.get_double("Initial temperature") + celsius;
      s.write_fields        = prm.get_bool("Write fields");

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
              named.first, parse_point(file, p + "Probes", named.second, dim));
          }

      // --- mesh
      prm.enter_subsection("Mesh");
      {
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
            const auto size = parse_point(
              file, q + "Block size", prm.get("Block size"), dim, true);
            std::vector<double> cells;
            try
              {
                cells = to_doubles(prm.get("Block cells"));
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
            const std::string cavity = trim(prm.get("Cavity"));
            if (!cavity.empty())
              {
                std::vector<double> c;
                try
                  {
                    c = to_doubles(cavity);
                  }
                catch (const std::invalid_argument &e)
                  {
                    throw InputError(file,
                                     q + "Cavity",
                                     e.what(),
                                     "2 dim numbers [m]");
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
            const std::string boxes = trim(prm.get("Material boxes"));
            if (!boxes.empty())
              for (const auto &entry : split(boxes, ';'))
                {
                  if (entry.empty())
                    continue;
                  std::pair<std::string, std::string> named;
                  std::vector<double>                 c;
                  try
                    {
                      named = split_named(entry);
                      c     = to_doubles(named.second);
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
      }
      prm.leave_subsection();

      // --- materials: the library, then user sections on top of it
      std::map<std::string, MouldMaterial> known = mould_material_library();
      for (unsigned int i = 1; i <= n_material_sections; ++i)
        {
          const std::string section = "Material " + std::to_string(i);
          const std::string q       = p + section + "/";
          prm.enter_subsection(section);
          const std::string name = trim(prm.get("Name"));
          if (!name.empty())
            {
              std::string base = trim(prm.get("Base"));
              if (base.empty() && known.count(name) > 0)
                base = name;
              MouldMaterial m;
              const bool    has_base = !base.empty();
              if (has_base)
                {
                  if (known.count(base) == 0)
                    throw InputError(file,
                                     q + "Base",
                                     "unknown material '" + base + "'",
                                     library_names());
                  m = known.at(base);
                }
              m.name                = name;
              const std::string rho = trim(prm.get("Density"));
              const std::string k   = trim(prm.get("Thermal conductivity"));
              const std::string cp  = trim(prm.get("Specific heat"));
              if (!has_base && (rho.empty() || k.empty() || cp.empty()))
                throw InputError(
                  file,
                  q + (rho.empty() ? "Density" :
                       k.empty()   ? "Thermal conductivity" :
                                     "Specific heat"),
                  "material '" + name +
                    "' is not in the library and needs every property",
                  "a value, or Base = a library material");
              if (!rho.empty())
                m.density =
                  parse_table(
                    file, q + "Density", rho, 0., 0., 0., true, "> 0 [kg/m^3]")
                    .value(0.);
              if (!k.empty())
                m.conductivity = parse_table(file,
                                             q + "Thermal conductivity",
                                             k,
                                             celsius,
                                             0.,
                                             0.,
                                             true,
                                             "> 0 [W/(m K)], or T[°C]: k, ...");
              if (!cp.empty())
                m.specific_heat =
                  parse_table(file,
                              q + "Specific heat",
                              cp,
                              celsius,
                              0.,
                              0.,
                              true,
                              "> 0 [J/(kg K)], or T[°C]: c_p, ...");
              if (!rho.empty() && rho.find(':') != std::string::npos)
                throw InputError(file,
                                 q + "Density",
                                 "must be a constant",
                                 "> 0 [kg/m^3]");
              known[name] = m;
            }
          prm.leave_subsection();
        }
      prm.enter_subsection("Materials");
      {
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
      }
      prm.leave_subsection();

      // --- boundaries
      std::vector<std::string> named_boundaries;
      for (unsigned int i = 1; i <= n_boundary_sections; ++i)
        {
          const std::string section = "Boundary " + std::to_string(i);
          const std::string q       = p + section + "/";
          prm.enter_subsection(section);
          MouldBoundary b;
          b.parameter_path = p + section;
          for (const auto &n : split(prm.get("Name"), ','))
            if (!n.empty())
              b.names.push_back(n);
          if (!b.names.empty())
            {
              const std::string type = prm.get("Type");
              for (const BoundaryType t : {BoundaryType::adiabatic,
                                           BoundaryType::temperature,
                                           BoundaryType::heat_flux,
                                           BoundaryType::convection,
                                           BoundaryType::radiation,
                                           BoundaryType::cooling_channel})
                if (boundary_type_name(t) == type)
                  b.type = t;
              b.temperature =
                parse_table(file,
                            q + "Temperature",
                            prm.get("Temperature"),
                            0.,
                            celsius,
                            0.,
                            true,
                            "[°C] > -273.15, or t[s]: T[°C], ...");
              b.heat_flux = parse_table(file,
                                        q + "Heat flux",
                                        prm.get("Heat flux"),
                                        0.,
                                        0.,
                                        -1e300,
                                        false,
                                        "[W/m^2], or t[s]: q, ...");
              b.heat_transfer_coefficient =
                parse_table(file,
                            q + "Heat transfer coefficient",
                            prm.get("Heat transfer coefficient"),
                            0.,
                            0.,
                            0.,
                            false,
                            ">= 0 [W/(m^2 K)], or t[s]: h, ...");
              b.emissivity = prm.get_double("Emissivity");
              if (b.type == BoundaryType::radiation && !(b.emissivity > 0.))
                throw InputError(file,
                                 q + "Emissivity",
                                 "a radiation boundary needs an emissivity",
                                 "0 < eps <= 1");
              for (const auto &n : b.names)
                {
                  if (std::find(named_boundaries.begin(),
                                named_boundaries.end(),
                                n) != named_boundaries.end())
                    throw InputError(file,
                                     q + "Name",
                                     "boundary '" + n +
                                       "' already has a condition");
                  if (standalone && std::find(s.cavity_boundaries.begin(),
                                              s.cavity_boundaries.end(),
                                              n) != s.cavity_boundaries.end())
                    throw InputError(
                      file,
                      q + "Name",
                      "'" + n +
                        "' is a cavity boundary; its condition is Mould/Cavity (or the coupling)");
                  named_boundaries.push_back(n);
                }
              s.boundaries.push_back(b);
            }
          prm.leave_subsection();
        }

      // --- time integration and solvers
      prm.enter_subsection("Time integration");
      s.time_scheme =
        prm.get("Scheme") == "arkode" ? TimeScheme::arkode : TimeScheme::theta;
      s.theta                     = prm.get_double("Theta");
      s.nonlinear_tolerance       = prm.get_double("Nonlinear tolerance");
      s.max_nonlinear_iterations  = prm.get_integer("Max nonlinear iterations");
      s.arkode_relative_tolerance = prm.get_double("ARKODE relative tolerance");
      s.arkode_absolute_tolerance = prm.get_double("ARKODE absolute tolerance");
      s.arkode_maximum_order      = prm.get_integer("ARKODE maximum order");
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
      prm.enter_subsection("Refinement");
      s.adaptive_refinement  = prm.get_bool("Adaptive");
      s.refinement_interval  = prm.get_integer("Interval");
      s.max_cells            = prm.get_integer("Max cells");
      s.refine_fraction      = prm.get_double("Refine fraction");
      s.coarsen_fraction     = prm.get_double("Coarsen fraction");
      s.max_refinement_level = prm.get_integer("Max level");
      if (s.refine_fraction + s.coarsen_fraction > 1.)
        throw InputError(file,
                         p + "Refinement/Refine fraction",
                         "refine and coarsen fractions add up to more than 1",
                         "sum <= 1");
      prm.leave_subsection();

      // --- stand-alone cavity and die cycling
      s.cavity_condition.parameter_path = p + "Cavity";
      s.cavity_condition.names          = s.cavity_boundaries;
      if (standalone)
        {
          prm.enter_subsection("Cavity");
          const std::string melt = trim(prm.get("Melt temperature"));
          if (!melt.empty())
            {
              s.cavity_condition.type = BoundaryType::melt_contact;
              s.cavity_condition.temperature =
                parse_table(file,
                            p + "Cavity/Melt temperature",
                            melt,
                            0.,
                            celsius,
                            0.,
                            true,
                            "[°C], or t[s]: T[°C], ...");
              s.cavity_condition.heat_transfer_coefficient =
                parse_table(file,
                            p + "Cavity/Interfacial heat transfer coefficient",
                            prm.get("Interfacial heat transfer coefficient"),
                            0.,
                            0.,
                            0.,
                            false,
                            ">= 0 [W/(m^2 K)], or t[s]: h, ...");
            }
          prm.leave_subsection();

          prm.enter_subsection("Die cycling");
          s.n_cycles               = prm.get_integer("Number of cycles");
          const std::string q      = p + "Die cycling/Phases";
          const std::string phases = trim(prm.get("Phases"));
          for (const auto &entry : split(phases, ';'))
            {
              if (entry.empty())
                continue;
              std::pair<std::string, std::string> named;
              std::vector<double>                 v;
              try
                {
                  named = split_named(entry);
                  v     = to_doubles(named.second);
                }
              catch (const std::invalid_argument &e)
                {
                  throw InputError(file,
                                   q,
                                   e.what(),
                                   "name: duration, h, T; ...");
                }
              if (v.size() != 3 || !(v[0] > 0.) || v[1] < 0. ||
                  v[2] <= -celsius)
                throw InputError(
                  file,
                  q,
                  "phase '" + named.first +
                    "' needs duration > 0 [s], h >= 0 [W/(m^2 K)], T [°C]",
                  "name: duration, h, T; ...");
              CyclePhase phase;
              phase.name                      = named.first;
              phase.duration                  = v[0];
              phase.heat_transfer_coefficient = v[1];
              phase.temperature               = v[2] + celsius;
              s.cycle_phases.push_back(phase);
            }
          if (s.n_cycles > 0 && s.cycle_phases.empty())
            throw InputError(file,
                             q,
                             "die cycling needs at least one phase",
                             "name: duration, h, T; ...");
          prm.leave_subsection();
        }

      prm.leave_subsection();
      return s;
    }
  } // namespace fem
} // namespace sphcast
