#ifndef sphcast_prepare_mould_builder_h
#define sphcast_prepare_mould_builder_h

#include <functional>
#include <map>
#include <sphcast/prepare/prepare_settings.h>
#include <sphcast/prepare/triangle_surface.h>
#include <string>
#include <vector>

namespace sphcast
{
  namespace prepare
  {
    /**
     * What MouldBuilder made, for the starter case and the report.
     */
    struct PreparedMould
    {
      /// The cavity surface (part and gating, the inlet included), oriented
      /// outward (normals into the mould), as the SPH walls want it.
      TriangleSurface cavity;
      /// The inlet's faces (part of `cavity`).
      TriangleSurface inlet;
      /// Cavity volume and wall area (without the inlet) [m^3], [m^2].
      double cavity_volume = 0., cavity_wall_area = 0.;
      /// The part alone: volume [m^3], area [m^2] and bounding box [m].
      double                part_volume = 0., part_area = 0.;
      std::array<Point3, 2> part_box{};
      /// Cavity bounding box [m].
      std::array<Point3, 2> cavity_box{};
      /// The inlet: area [m^2], centroid [m], the plane's coordinate [m].
      double inlet_area = 0.;
      Point3 inlet_centre{};
      /// The thinnest wall of the cavity (5 % of its surface is thinner)
      /// [m].
      double thinnest_wall = 0.;
      /// Mould cell sizes used: at the cavity and far from it [m].
      double cavity_cell_size = 0., cell_size = 0.;
      /// Mesh counts (hexahedra, nodes).
      std::size_t n_cells = 0, n_nodes = 0;
      /// Mould material group name -> library material.
      std::vector<std::pair<std::string, std::string>> materials;
      /// Boundary group names of the mesh, in tag order.
      std::vector<std::string> boundaries;
      /// Mould volume by material group [m^3].
      std::map<std::string, double> group_volume;
      /// Volume of every gating shape by role [m^3].
      std::map<std::string, double> gating_volume;
    };

    /**
     * Builds the cavity and the mould around it with the gmsh C++ API and
     * its OpenCASCADE kernel, and meshes the mould.
     *
     * 1. The part (an STL checked by TriangleSurface and turned into an
     *    OpenCASCADE solid face by face, or a STEP file read as it is) and
     *    the gating shapes are fused into one cavity; a shape that does not
     *    join it is refused by name.
     * 2. The mould block is the cavity's bounding box grown by the margin,
     *    except on the inlet side, where it ends flush with the cavity:
     *    the cavity's faces in that plane are the `inlet`. Chills are cut
     *    out of the block as their own material; cooling channels are
     *    drilled through a die; a parting plane splits the die into
     *    `moving_half` and `fixed_half`. Everything is fragmented into one
     *    conforming model and the cavity's volume removed: the mould mesh
     *    has a hole where the melt goes, whose wall is `cavity`.
     * 3. The mould is meshed in tetrahedra graded from the cavity wall to
     *    the outer faces, each split into four hexahedra (gmsh's
     *    subdivision), because the mould solver uses p4est meshes of
     *    hexahedra. Faces: `cavity`, `inlet`, `outer`, `cooling_channel`.
     * 4. The cavity surface for the SPH walls is the mesh faces of `cavity`
     *    and `inlet`, split into triangles: the SPH walls and the mould's
     *    hole coincide.
     */
    class MouldBuilder
    {
    public:
      /// Keep @p settings (parsed) for build().
      explicit MouldBuilder(const PrepareSettings &settings);

      /**
       * Build and mesh; hand the result to @p accept (which throws to refuse
       * it); then create the folders and write the mould mesh @p msh_file
       * (gmsh 2.2 ASCII) and the cavity @p stl_file. Nothing is written when
       * the geometry is refused.
       * @throws sphcast::InputError for geometry that cannot make a mould
       *   (the file or parameter, the place and what is wrong).
       */
      PreparedMould
      build(const std::string                                &msh_file,
            const std::string                                &stl_file,
            const std::function<void(const PreparedMould &)> &accept) const;

    private:
      PrepareSettings settings;
    };
  } // namespace prepare
} // namespace sphcast

#endif
