// The mould mesh: gmsh files with named physical groups, or a generated
// block with a box cavity.
#include "mould_mesh.h"

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>
#include <fstream>
#include <set>
#include <sphcast/common/input_error.h>
#include <sstream>

namespace sphcast
{
  namespace fem
  {
    namespace
    {
      const std::string mesh_parameter = "Mould/Mesh/File";

      /// Generated block: face ids of the six sides and of the cavity.
      enum BlockBoundary : unsigned int
      {
        left   = 0,
        right  = 1,
        bottom = 2,
        top    = 3,
        front  = 4,
        back   = 5,
        cavity = 6
      };

      template <int dim>
      MouldMeshNames
      generate_block(const MouldSettings &s, dealii::Triangulation<dim> &serial)
      {
        using namespace dealii;
        std::vector<unsigned int> repetitions(dim);
        Point<dim>                lower, upper;
        for (int d = 0; d < dim; ++d)
          {
            repetitions[d] = s.block_cells[d];
            upper[d]       = s.block_size[d];
          }
        Triangulation<dim> block;
        GridGenerator::subdivided_hyper_rectangle(block,
                                                  repetitions,
                                                  lower,
                                                  upper);

        bool has_cavity = true;
        for (int d = 0; d < dim; ++d)
          has_cavity = has_cavity && s.cavity_upper[d] > s.cavity_lower[d];
        auto inside = [&](const Point<dim>            &c,
                          const std::array<double, 3> &lo,
                          const std::array<double, 3> &hi) {
          for (int d = 0; d < dim; ++d)
            if (c[d] < lo[d] || c[d] > hi[d])
              return false;
          return true;
        };

        if (has_cavity)
          {
            // The cavity is the union of the cells centred in the box: exact
            // when the box lies on cell faces, which the case should arrange.
            std::set<typename Triangulation<dim>::active_cell_iterator> removed;
            for (const auto &cell : block.active_cell_iterators())
              if (inside(cell->center(), s.cavity_lower, s.cavity_upper))
                removed.insert(cell);
            if (removed.empty())
              throw InputError(s.input_file,
                               "Mould/Mesh/Cavity",
                               "the cavity contains no cell centre; refine "
                               "Block cells",
                               "a box covering at least one cell");
            if (removed.size() == block.n_active_cells())
              throw InputError(s.input_file,
                               "Mould/Mesh/Cavity",
                               "the cavity removes the whole block");
            GridGenerator::create_triangulation_with_removed_cells(block,
                                                                   removed,
                                                                   serial);
          }
        else
          serial.copy_triangulation(block);

        MouldMeshNames names;
        names.source             = "generated block";
        names.materials["mould"] = {0};
        unsigned int next_id     = 1;
        for (const auto &box : s.material_boxes)
          if (names.materials.count(box.first) == 0)
            names.materials[box.first] = {next_id++};
        for (const auto &cell : serial.active_cell_iterators())
          {
            cell->set_material_id(0);
            for (const auto &box : s.material_boxes)
              if (inside(cell->center(), box.second[0], box.second[1]))
                cell->set_material_id(names.materials[box.first][0]);
          }

        const double tolerance =
          1e-10 *
          *std::max_element(s.block_size.begin(), s.block_size.begin() + dim);
        for (const auto &cell : serial.active_cell_iterators())
          for (const unsigned int f : cell->face_indices())
            if (cell->face(f)->at_boundary())
              {
                const Point<dim> c  = cell->face(f)->center();
                unsigned int     id = cavity;
                for (int d = 0; d < dim; ++d)
                  {
                    if (std::abs(c[d]) < tolerance)
                      id = 2 * d;
                    else if (std::abs(c[d] - s.block_size[d]) < tolerance)
                      id = 2 * d + 1;
                  }
                cell->face(f)->set_boundary_id(id);
              }
        const char *side_names[6] = {
          "left", "right", "bottom", "top", "front", "back"};
        for (unsigned int i = 0; i < 2 * dim; ++i)
          {
            names.boundaries[side_names[i]] = {i};
            names.boundaries["outer"].push_back(i);
          }
        if (has_cavity)
          names.boundaries["cavity"] = {cavity};
        return names;
      }
    } // namespace



    std::vector<std::tuple<int, unsigned int, std::string>>
    read_gmsh_physical_names(const std::string &file,
                             const std::string &input_file)
    {
      std::ifstream in(file);
      if (!in)
        throw InputError(input_file,
                         mesh_parameter,
                         "cannot open mesh file '" + file + "'",
                         "a readable gmsh .msh file");
      std::string line;
      std::getline(in, line);
      if (line.rfind("$MeshFormat", 0) != 0)
        throw InputError(input_file,
                         mesh_parameter,
                         "'" + file + "' is not a gmsh mesh (no $MeshFormat)",
                         "a gmsh .msh file (ASCII, format 2.2 or 4.1)");
      std::vector<std::tuple<int, unsigned int, std::string>> names;
      while (std::getline(in, line))
        if (line.rfind("$PhysicalNames", 0) == 0)
          {
            std::getline(in, line);
            const unsigned long n = std::stoul(line);
            for (unsigned long i = 0; i < n && std::getline(in, line); ++i)
              {
                std::istringstream entry(line);
                int                d   = -1;
                unsigned int       tag = 0;
                entry >> d >> tag;
                const auto q0 = line.find('"');
                const auto q1 = line.rfind('"');
                if (!entry || q0 == std::string::npos || q1 <= q0)
                  throw InputError(input_file,
                                   mesh_parameter,
                                   "'" + file +
                                     "': malformed $PhysicalNames line '" +
                                     line + "'");
                names.emplace_back(d, tag, line.substr(q0 + 1, q1 - q0 - 1));
              }
            break;
          }
      return names;
    }



    template <int dim>
    MouldMeshNames
    create_mould_mesh(const MouldSettings                               &s,
                      dealii::parallel::distributed::Triangulation<dim> &tria)
    {
      using namespace dealii;
      Triangulation<dim> serial;
      MouldMeshNames     names;
      if (s.mesh_source == "file")
        {
          const auto physical =
            read_gmsh_physical_names(s.mesh_file, s.input_file);
          names.source = s.mesh_file;
          for (const auto &[d, tag, name] : physical)
            {
              if (d == dim)
                names.materials[name].push_back(tag);
              else if (d == dim - 1)
                names.boundaries[name].push_back(tag);
            }
          if (names.materials.empty())
            throw InputError(s.input_file,
                             mesh_parameter,
                             "'" + s.mesh_file + "' has no named " +
                               std::to_string(dim) +
                               "D physical group (the materials)",
                             "a .msh with $PhysicalNames");
          try
            {
              GridIn<dim> grid_in;
              grid_in.attach_triangulation(serial);
              std::ifstream in(s.mesh_file);
              grid_in.read_msh(in);
            }
          catch (const std::exception &e)
            {
              std::string what = e.what();
              // deal.II's messages span many lines; the gist is enough here.
              const auto pos = what.find("Additional information:");
              if (pos != std::string::npos)
                what = what.substr(pos + 23);
              for (auto &c : what)
                if (c == '\n')
                  c = ' ';
              throw InputError(s.input_file,
                               mesh_parameter,
                               "cannot read mesh '" + s.mesh_file +
                                 "': " + what,
                               "a gmsh .msh file (ASCII 2.2 or 4.1) of " +
                                 std::to_string(dim) +
                                 "D quadrilaterals/hexahedra");
            }
          if (!serial.all_reference_cells_are_hyper_cube())
            throw InputError(s.input_file,
                             mesh_parameter,
                             "'" + s.mesh_file +
                               "' has triangles or tetrahedra",
                             "quadrilaterals/hexahedra (gmsh: Recombine)");
          if (s.mesh_scale != 1.)
            GridTools::scale(s.mesh_scale, serial);
        }
      else
        names = generate_block<dim>(s, serial);

      tria.copy_triangulation(serial);
      if (s.global_refinements > 0)
        tria.refine_global(s.global_refinements);
      return names;
    }

    template MouldMeshNames
    create_mould_mesh<2>(const MouldSettings &,
                         dealii::parallel::distributed::Triangulation<2> &);
    template MouldMeshNames
    create_mould_mesh<3>(const MouldSettings &,
                         dealii::parallel::distributed::Triangulation<3> &);
  } // namespace fem
} // namespace sphcast
