#ifndef sphcast_sph_scene_geometry_h
#define sphcast_sph_scene_geometry_h

#include <memory>
#include <sphcast/sph/scene_settings.h>
#include <sphcast/sph/vec.h>
#include <string>
#include <vector>

namespace sphcast
{
  namespace sph
  {
    template <int dim>
    class SurfaceMesh;

    /**
     * The static solid of a scene (containers, solid boxes, planes,
     * cylinders, closed surfaces) as a signed distance: positive in the
     * fluid space, negative inside the solid [m]. The fluid space is the
     * intersection of the primitives' fluid spaces (so one container plus
     * obstacles and cavities is fine, two disjoint tanks are not).
     *
     * It lays the particles: fluid on the lattice `origin + (i + 1/2) dp`
     * inside fluid blocks and filled cavities, wall layers where
     * `-n_layers dp < distance <= 0`. With the lattice aligned to the walls,
     * the wall surface lies half a spacing between the outermost fluid and
     * innermost wall particle, as dummy-particle walls want.
     */
    template <int dim>
    class SceneGeometry
    {
    public:
      /**
       * @param settings the scene (geometry read from it; surfaces loaded)
       * @param file     input file name for InputError messages
       * @throws sphcast::InputError on a bad surface file, an empty box or a
       *         fluid box that reaches outside every container and cavity
       */
      SceneGeometry(const SceneSettings &settings, const std::string &file);
      ~SceneGeometry();

      /// Signed distance to the solid [m], positive in the fluid space;
      /// accurate within `accuracy` of the surface, its sign everywhere.
      double
      distance(const Vec<dim> &x) const;

      /// Whether @p x lies in a cavity surface to be filled with fluid.
      bool
      in_filled_cavity(const Vec<dim> &x) const;

      /// Lower and upper corner of the box that holds all finite geometry
      /// (or the domain when given) [m].
      const Vec<dim> &
      lower() const
      {
        return lower_;
      }
      const Vec<dim> &
      upper() const
      {
        return upper_;
      }

      /// Lattice origin: the lower corner of the first container, fluid
      /// block or surface, so that axis-aligned walls fall between particles.
      const Vec<dim> &
      lattice_origin() const
      {
        return origin_;
      }

    private:
      /// Whether @p x lies inside a container box or a cavity surface.
      bool
      in_a_container(const Vec<dim> &x) const;

      /// Refuse a fluid box that reaches outside every container and
      /// cavity of an enclosed scene (InputError naming the box).
      void
      check_fluid_blocks(const std::string &file) const;

      const SceneSettings                           &settings_;
      std::vector<std::unique_ptr<SurfaceMesh<dim>>> surfaces_;
      Vec<dim>                                       lower_, upper_, origin_;
      double                                         accuracy_;
    };

    /// Point3 to Vec<dim>.
    template <int dim>
    inline Vec<dim>
    to_vec(const Point3 &p)
    {
      Vec<dim> v;
      for (int d = 0; d < dim; ++d)
        v[d] = p[d];
      return v;
    }

    /// Signed distance to an axis-aligned box, negative inside [m].
    template <int dim>
    inline double
    box_distance(const Vec<dim> &x, const Vec<dim> &lo, const Vec<dim> &hi)
    {
      double outside = 0., inside = -1e300;
      for (int d = 0; d < dim; ++d)
        {
          const double q = std::max(lo[d] - x[d], x[d] - hi[d]);
          if (q > 0.)
            outside += q * q;
          inside = std::max(inside, q);
        }
      return outside > 0. ? std::sqrt(outside) : inside;
    }

    /// Whether @p x is inside the box (inclusive lower, exclusive upper).
    template <int dim>
    inline bool
    in_box(const Vec<dim> &x, const Box &b)
    {
      for (int d = 0; d < dim; ++d)
        if (x[d] < b.lower[d] || x[d] >= b.upper[d])
          return false;
      return true;
    }

    /// Whether a box is empty or unset (lower == upper in some direction).
    inline bool
    is_empty(const Box &b, const int dim)
    {
      for (int d = 0; d < dim; ++d)
        if (!(b.upper[d] > b.lower[d]))
          return true;
      return false;
    }
  } // namespace sph
} // namespace sphcast

#endif
