// The input of `sphcast prepare`: declared and parsed next to each other.
#include <cmath>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/patterns.h>
#include <filesystem>
#include <sphcast/common/input_error.h>
#include <sphcast/common/list_parsing.h>
#include <sphcast/prepare/prepare_settings.h>
#include <stdexcept>

namespace sphcast
{
  namespace prepare
  {
    namespace
    {
      using dealii::ParameterHandler;
      using dealii::Patterns::Anything;
      using dealii::Patterns::Double;
      using dealii::Patterns::Selection;
      using list_parsing::split;
      using list_parsing::split_items;
      using list_parsing::to_numbers;
      using list_parsing::trim;

      /// The gating roles, in the order of the input and of the report.
      const std::vector<std::pair<const char *, const char *>> gating_roles = {
        {"Pouring cup", "the basin the ladle pours into"},
        {"Sprue", "the down-sprue from the cup to the runner"},
        {"Runners", "the horizontal channels to the gates"},
        {"Gates", "the openings into the part"},
        {"Risers", "feeders on the part, last to freeze"},
        {"Overflows", "volumes the first, cold melt runs into"}};

      const char *shape_syntax =
        "'box: x0,y0,z0 : x1,y1,z1', 'cylinder: x,y,z : dx,dy,dz : r' or "
        "'cone: x,y,z : dx,dy,dz : r0 : r1' [m], items separated by ';'";

      Point3
      parse_point(const std::string &text,
                  const std::string &file,
                  const std::string &parameter)
      {
        std::vector<double> v;
        try
          {
            v = to_numbers(text);
          }
        catch (const std::invalid_argument &e)
          {
            throw InputError(file, parameter, e.what(), "x, y, z [m]");
          }
        if (v.size() != 3)
          throw InputError(file,
                           parameter,
                           "'" + text + "' has " + std::to_string(v.size()) +
                             " coordinates",
                           "x, y, z [m]");
        return {v[0], v[1], v[2]};
      }

      std::vector<Shape>
      parse_shapes(const std::string &text,
                   const std::string &file,
                   const std::string &parameter)
      {
        std::vector<Shape> shapes;
        unsigned int       i = 0;
        for (const auto &item : split_items(text, ';'))
          shapes.push_back(Shape::parse(item, file, parameter, ++i));
        return shapes;
      }

      /// `x = 0.01` -> (0, 0.01); `none` -> (-1, 0).
      std::pair<int, double>
      parse_plane(const std::string &text,
                  const std::string &file,
                  const std::string &parameter)
      {
        const std::string t = trim(text);
        if (t == "none" || t.empty())
          return {-1, 0.};
        const auto        parts = split(t, '=');
        const std::string allowed =
          "none, or 'x = VALUE', 'y = ...', 'z = ...' [m]";
        if (parts.size() != 2 || parts[0].size() != 1 ||
            std::string("xyz").find(parts[0][0]) == std::string::npos)
          throw InputError(file,
                           parameter,
                           "'" + t + "' is not a plane",
                           allowed);
        try
          {
            return {static_cast<int>(std::string("xyz").find(parts[0][0])),
                    list_parsing::to_number(parts[1])};
          }
        catch (const std::invalid_argument &e)
          {
            throw InputError(file, parameter, e.what(), allowed);
          }
      }
    } // namespace



    Shape
    Shape::parse(const std::string &text,
                 const std::string &file,
                 const std::string &parameter,
                 const unsigned int index)
    {
      Shape s;
      s.origin = parameter + ", item " + std::to_string(index);
      std::pair<std::string, std::string> named;
      try
        {
          named = list_parsing::split_named(text);
        }
      catch (const std::invalid_argument &e)
        {
          throw InputError(file, s.origin, e.what(), shape_syntax);
        }
      const auto parts  = split(named.second, ':');
      auto       radius = [&](const std::string &r) {
        double value = 0.;
        try
          {
            value = list_parsing::to_number(r);
          }
        catch (const std::invalid_argument &e)
          {
            throw InputError(file, s.origin, e.what(), shape_syntax);
          }
        if (!(value > 0.))
          throw InputError(file,
                           s.origin,
                           "radius " + trim(r) + " is not positive",
                           "a radius > 0 [m]");
        return value;
      };
      if (named.first == "box" && parts.size() == 2)
        {
          s.kind        = Kind::box;
          const auto p0 = parse_point(parts[0], file, s.origin);
          const auto p1 = parse_point(parts[1], file, s.origin);
          for (int d = 0; d < 3; ++d)
            {
              s.a[d] = std::min(p0[d], p1[d]);
              s.b[d] = std::max(p0[d], p1[d]);
              if (!(s.b[d] > s.a[d]))
                throw InputError(file,
                                 s.origin,
                                 "box '" + trim(text) + "' is flat along " +
                                   std::string(1, "xyz"[d]),
                                 "two opposite corners of a box with volume");
            }
        }
      else if ((named.first == "cylinder" && parts.size() == 3) ||
               (named.first == "cone" && parts.size() == 4))
        {
          s.kind = named.first == "cylinder" ? Kind::cylinder : Kind::cone;
          s.a    = parse_point(parts[0], file, s.origin);
          s.b    = parse_point(parts[1], file, s.origin);
          s.r0   = radius(parts[2]);
          s.r1   = s.kind == Kind::cylinder ? s.r0 : radius(parts[3]);
          if (!(s.b[0] * s.b[0] + s.b[1] * s.b[1] + s.b[2] * s.b[2] > 0.))
            throw InputError(file,
                             s.origin,
                             "the axis of '" + trim(text) + "' is zero",
                             "an axis vector from one end to the other [m]");
        }
      else
        throw InputError(file,
                         s.origin,
                         "'" + trim(text) + "' is not a shape",
                         shape_syntax);
      return s;
    }



    std::array<double, 2>
    Shape::extent(const int d) const
    {
      if (kind == Kind::box)
        return {a[d], b[d]};
      // An end disc of radius r normal to the unit axis n reaches
      // r sqrt(1 - n_d^2) beyond its centre along d.
      const double length = std::sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
      const double n_d    = b[d] / length;
      const double s      = std::sqrt(std::max(0., 1. - n_d * n_d));
      const double e0 = a[d], e1 = a[d] + b[d];
      return {std::min(e0 - r0 * s, e1 - r1 * s),
              std::max(e0 + r0 * s, e1 + r1 * s)};
    }



    double
    Shape::volume() const
    {
      if (kind == Kind::box)
        return (b[0] - a[0]) * (b[1] - a[1]) * (b[2] - a[2]);
      const double length = std::sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
      return M_PI * length * (r0 * r0 + r0 * r1 + r1 * r1) / 3.;
    }



    double
    Shape::cooling_area() const
    {
      if (kind == Kind::box)
        {
          const double x = b[0] - a[0], y = b[1] - a[1], z = b[2] - a[2];
          return 2. * (x * y + y * z) + x * z;
        }
      const double length = std::sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
      const double slant  = std::sqrt(length * length + (r1 - r0) * (r1 - r0));
      return M_PI * (r0 + r1) * slant + M_PI * r1 * r1;
    }



    void
    PrepareSettings::declare_parameters(ParameterHandler &prm)
    {
      prm.declare_entry("Case name",
                        "case",
                        Anything(),
                        "Name of the prepared case: the outputs are NAME.prm "
                        "(the starter case), NAME.msh (the mould) and "
                        "NAME_cavity.stl (the cavity for the SPH walls).");

      prm.enter_subsection("Part");
      prm.declare_entry("File",
                        "",
                        Anything(),
                        "The part: a closed, outward-oriented STL surface "
                        "(ASCII or binary) or a STEP file (.step, .stp), "
                        "relative to this input file.");
      prm.declare_entry("Scale",
                        "1",
                        Double(0.),
                        "Length of the part file's unit in metres [m] "
                        "(0.001 for a part in mm).");
      prm.declare_entry("Translation",
                        "0, 0, 0",
                        Anything(),
                        "Shift applied after the scale [m]: places the part "
                        "in the case's frame (y up, gravity along -y).");
      prm.leave_subsection();

      prm.enter_subsection("Gating");
      for (const auto &role : gating_roles)
        prm.declare_entry(role.first,
                          "",
                          Anything(),
                          std::string("Cavity shapes: ") + role.second + "; " +
                            shape_syntax +
                            ". Fused with the part into one cavity.");
      prm.declare_entry("Gating file",
                        "",
                        Anything(),
                        "The user's own gating as a closed STL in the part "
                        "file's unit and placement, fused like the shapes; "
                        "empty: none.");
      prm.leave_subsection();

      prm.enter_subsection("Mould");
      prm.declare_entry("Kind",
                        "sand",
                        Selection("sand|die"),
                        "sand: a sand box around the cavity, poured through "
                        "the top; die: a steel die split by the parting "
                        "plane, with cooling channels, filled through a "
                        "gate.");
      prm.declare_entry("Margin",
                        "0.04",
                        Double(0.),
                        "Mould material around the cavity's bounding box "
                        "[m] (not on the inlet side, where the mould ends "
                        "flush with the cavity).");
      prm.declare_entry("Mould material",
                        "",
                        Anything(),
                        "Library material of the mould (silica_sand, "
                        "h13_steel, copper); empty: silica_sand for sand, "
                        "h13_steel for a die.");
      prm.declare_entry("Chills",
                        "",
                        Anything(),
                        std::string("Chill shapes, each touching the "
                                    "cavity: ") +
                          shape_syntax);
      prm.declare_entry("Chill material",
                        "copper",
                        Anything(),
                        "Library material of the chills.");
      prm.declare_entry("Cooling channels",
                        "",
                        Anything(),
                        std::string("Die only: channels drilled through the "
                                    "die (cylinders), boundary "
                                    "cooling_channel; none may cut the "
                                    "cavity. ") +
                          shape_syntax);
      prm.declare_entry("Parting plane",
                        "none",
                        Anything(),
                        "Die only: 'x = VALUE', 'y = ...' or 'z = ...' [m], "
                        "the plane through the cavity that splits the die "
                        "into the halves moving_half (below) and fixed_half "
                        "(above); none: one die block.");
      prm.declare_entry("Inlet side",
                        "",
                        Selection("|+x|-x|+y|-y|+z|-z"),
                        "The mould face the melt enters through; the mould "
                        "ends flush with the cavity there and the cavity's "
                        "faces in that plane are the inlet. Empty: +y (the "
                        "top) for sand, -y for a die.");
      prm.declare_entry("Cell size",
                        "0",
                        Double(0.),
                        "Size of the mould's cells far from the cavity [m]; "
                        "0: the margin.");
      prm.declare_entry("Cavity cell size",
                        "0",
                        Double(0.),
                        "Size of the mould's cells at the cavity wall [m]; "
                        "0: the cavity's thinnest wall, at most a third of "
                        "the margin.");
      prm.leave_subsection();

      prm.enter_subsection("Case");
      prm.declare_entry("Particles across the thinnest wall",
                        "6",
                        Double(2.),
                        "Sets the particle spacing: the cavity's thinnest "
                        "wall (ray cast across the cavity surface) over "
                        "this number [-].");
      prm.declare_entry("Particle spacing",
                        "0",
                        Double(0.),
                        "The particle spacing dp [m]; 0: from the line "
                        "above.");
      prm.declare_entry("Alloy",
                        "A356",
                        Selection("A356"),
                        "The melt (docs/model.md, Materials).");
      prm.declare_entry("Pouring temperature",
                        "700",
                        Double(-273.15),
                        "Temperature of the melt entering the cavity [°C].");
      prm.declare_entry("Initial mould temperature",
                        "20",
                        Double(-273.15),
                        "Temperature of the mould at the start [°C].");
      prm.declare_entry("Pouring speed",
                        "0.3",
                        Double(0.),
                        "Speed of the melt through the inlet [m/s].");
      prm.declare_entry("Interfacial heat transfer coefficient",
                        "500",
                        Double(0.),
                        "Melt-mould heat transfer coefficient of the whole "
                        "cavity wall [W/(m^2 K)].");
      prm.declare_entry("Melt probes",
                        "",
                        Anything(),
                        "Thermocouples in the casting 'name = x, y, z; ...' "
                        "[m], written to the case's Probes/Points (its "
                        "syntax).");
      prm.declare_entry("Mould probes",
                        "",
                        Anything(),
                        "Thermocouples in the mould 'name: x, y, z; ...' "
                        "[m], written to the case's Mould/Probes (its "
                        "syntax).");
      prm.leave_subsection();
    }



    void
    PrepareSettings::parse_parameters(ParameterHandler  &prm,
                                      const std::string &file)
    {
      input_file = file;
      case_name  = trim(prm.get("Case name"));
      if (case_name.empty() ||
          case_name.find_first_of("/\\ ") != std::string::npos)
        throw InputError(file,
                         "Case name",
                         "'" + case_name + "' cannot name files",
                         "a name without blanks or slashes");
      const auto folder = std::filesystem::path(file).parent_path();
      auto       beside = [&](const std::string &name) {
        return name.empty() ? name :
                                    (folder / name).lexically_normal().string();
      };

      prm.enter_subsection("Part");
      part_file = trim(prm.get("File"));
      if (part_file.empty())
        throw InputError(file,
                         "Part/File",
                         "no part is given",
                         "an STL or STEP file");
      part_file  = beside(part_file);
      part_scale = prm.get_double("Scale");
      if (!(part_scale > 0.))
        throw InputError(file, "Part/Scale", "must be positive", "> 0");
      part_translation =
        parse_point(prm.get("Translation"), file, "Part/Translation");
      prm.leave_subsection();
      if (!std::filesystem::exists(part_file))
        throw InputError(file,
                         "Part/File",
                         "cannot read '" + part_file + "'",
                         "an existing STL or STEP file");

      prm.enter_subsection("Gating");
      gating.clear();
      for (const auto &role : gating_roles)
        gating.emplace_back(role.first,
                            parse_shapes(prm.get(role.first),
                                         file,
                                         std::string("Gating/") + role.first));
      gating_file = beside(trim(prm.get("Gating file")));
      prm.leave_subsection();
      if (!gating_file.empty() && !std::filesystem::exists(gating_file))
        throw InputError(file,
                         "Gating/Gating file",
                         "cannot read '" + gating_file + "'",
                         "an existing closed STL");

      prm.enter_subsection("Mould");
      kind   = prm.get("Kind") == "die" ? MouldKind::die : MouldKind::sand;
      margin = prm.get_double("Margin");
      if (!(margin > 0.))
        throw InputError(file, "Mould/Margin", "must be positive", "> 0 [m]");
      mould_material = trim(prm.get("Mould material"));
      if (mould_material.empty())
        mould_material = kind == MouldKind::sand ? "silica_sand" : "h13_steel";
      chills         = parse_shapes(prm.get("Chills"), file, "Mould/Chills");
      chill_material = trim(prm.get("Chill material"));
      channels       = parse_shapes(prm.get("Cooling channels"),
                              file,
                              "Mould/Cooling channels");
      const auto plane =
        parse_plane(prm.get("Parting plane"), file, "Mould/Parting plane");
      parting_axis  = plane.first;
      parting_value = plane.second;
      if (kind == MouldKind::sand && !channels.empty())
        throw InputError(file,
                         "Mould/Cooling channels",
                         "a sand mould has no cooling channels",
                         "empty, or Mould/Kind = die");
      if (kind == MouldKind::sand && parting_axis >= 0)
        throw InputError(file,
                         "Mould/Parting plane",
                         "a sand box has no parting plane here",
                         "none, or Mould/Kind = die");
      for (const auto &c : channels)
        if (c.kind != Shape::Kind::cylinder)
          throw InputError(file,
                           c.origin,
                           "a cooling channel is a cylinder",
                           "cylinder: x,y,z : dx,dy,dz : r");
      std::string side = prm.get("Inlet side");
      if (side.empty())
        side = kind == MouldKind::sand ? "+y" : "-y";
      inlet_sign       = side[0] == '+' ? 1 : -1;
      inlet_axis       = side[1] - 'x';
      cell_size        = prm.get_double("Cell size");
      cavity_cell_size = prm.get_double("Cavity cell size");
      prm.leave_subsection();

      prm.enter_subsection("Case");
      particles_across = prm.get_double("Particles across the thinnest wall");
      particle_spacing = prm.get_double("Particle spacing");
      alloy            = prm.get("Alloy");
      pouring_temperature = prm.get_double("Pouring temperature");
      mould_temperature   = prm.get_double("Initial mould temperature");
      pouring_speed       = prm.get_double("Pouring speed");
      if (!(pouring_speed > 0.))
        throw InputError(file,
                         "Case/Pouring speed",
                         "must be positive",
                         "> 0 [m/s]");
      ihtc         = prm.get_double("Interfacial heat transfer coefficient");
      melt_probes  = trim(prm.get("Melt probes"));
      mould_probes = trim(prm.get("Mould probes"));
      prm.leave_subsection();
    }
  } // namespace prepare
} // namespace sphcast
