#ifndef sphcast_fem_mould_mesh_h
#define sphcast_fem_mould_mesh_h

// Internal to sphcast_fem: reading or generating the mould mesh.
#include <deal.II/distributed/tria.h>
#include <map>
#include <sphcast/fem/mould_settings.h>
#include <string>
#include <vector>

namespace sphcast
{
  namespace fem
  {
    /// Names of the mesh's material and boundary groups and their ids.
    struct MouldMeshNames
    {
      /// Material name -> material ids.
      std::map<std::string, std::vector<unsigned int>> materials;
      /// Boundary name -> boundary ids.
      std::map<std::string, std::vector<unsigned int>> boundaries;
      /// Where the mesh came from (the file, or "generated block"), for
      /// error messages.
      std::string source;
    };

    /**
     * Fill @p tria from the settings: a gmsh .msh file whose $PhysicalNames
     * give the group names, or a generated block with a box cavity. Applies
     * the scale and the global refinements. Throws InputError for a missing,
     * unreadable or non-mesh file or a mesh with simplex cells.
     */
    template <int dim>
    MouldMeshNames
    create_mould_mesh(const MouldSettings &settings,
                      dealii::parallel::distributed::Triangulation<dim> &tria);

    /**
     * The $PhysicalNames section of the gmsh file @p file: (dimension, tag,
     * name) triples. Throws InputError when the file cannot be opened or is
     * not a gmsh mesh.
     */
    std::vector<std::tuple<int, unsigned int, std::string>>
    read_gmsh_physical_names(const std::string &file,
                             const std::string &input_file);
  } // namespace fem
} // namespace sphcast

#endif
