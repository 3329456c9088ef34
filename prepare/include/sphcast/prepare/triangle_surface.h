#ifndef sphcast_prepare_triangle_surface_h
#define sphcast_prepare_triangle_surface_h

#include <array>
#include <sphcast/prepare/prepare_settings.h>
#include <string>
#include <vector>

namespace sphcast
{
  namespace prepare
  {
    /**
     * A triangulated surface with shared vertices: the part read from STL
     * before it goes to OpenCASCADE, and the cavity surface taken from the
     * mould mesh before it is written for the SPH walls.
     *
     * check() is what a casting tool must know before it builds a mould
     * around a surface: closed (every edge on exactly two triangles),
     * consistently oriented (every edge run once each way), outward (a
     * positive enclosed volume), no degenerate triangle and no two
     * triangles that cross. Each defect is reported with the place.
     */
    class TriangleSurface
    {
    public:
      /// An empty surface.
      TriangleSurface() = default;

      /**
       * Triangles given by their corners [m]; corners closer than
       * @p weld_tolerance [m] become one vertex.
       */
      TriangleSurface(const std::vector<std::array<Point3, 3>> &triangles,
                      double                                    weld_tolerance);

      /// Number of vertices and triangles.
      std::size_t
      n_vertices() const
      {
        return vertices.size();
      }
      std::size_t
      n_triangles() const
      {
        return triangles.size();
      }

      /// Vertex @p i [m].
      const Point3 &
      vertex(const std::size_t i) const
      {
        return vertices[i];
      }
      /// The vertex indices of triangle @p t, counter-clockwise seen from
      /// outside once oriented.
      const std::array<unsigned int, 3> &
      triangle(const std::size_t t) const
      {
        return triangles[t];
      }

      /**
       * The first defect of the list above as one sentence with its place
       * (`the edge at (x, y, z) m lies on 1 triangle`), or an empty string
       * for a closed, oriented, outward, non-intersecting surface.
       */
      std::string
      check() const;

      /**
       * Orient every triangle consistently with its neighbours (across
       * shared edges) and the whole surface outward. For surfaces built
       * from pieces whose orientation is arbitrary (the faces of a mesh).
       * Requires a closed, manifold surface.
       */
      void
      orient();

      /// Enclosed volume [m^3] (divergence theorem; negative when the
      /// triangles face inward).
      double
      enclosed_volume() const;

      /// Surface area [m^2].
      double
      area() const;

      /// Bounding box: lower and upper corner [m].
      std::array<Point3, 2>
      bounding_box() const;

      /**
       * The wall thickness of the enclosed solid: from each triangle's
       * centroid a ray along the inward normal to the first other triangle
       * it meets. Returns the thickness below which @p area_fraction of
       * the surface lies [m] (a low fraction ignores the few rays that
       * graze an edge).
       */
      double
      thickness(double area_fraction) const;

      /// Write as ASCII STL with outward normals, named @p solid_name.
      void
      write_stl(const std::string &file, const std::string &solid_name) const;

    private:
      std::vector<Point3>                      vertices;
      std::vector<std::array<unsigned int, 3>> triangles;
    };
  } // namespace prepare
} // namespace sphcast

#endif
