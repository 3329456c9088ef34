#ifndef sphcast_sph_surface_mesh_h
#define sphcast_sph_surface_mesh_h

#include <array>
#include <sphcast/sph/vec.h>
#include <string>
#include <vector>

namespace sphcast
{
  namespace sph
  {
    /**
     * A closed surface for geometry input: triangles read from STL (ASCII or
     * binary) in 3D, segments of a closed polyline (`x y` per line, last
     * point equal to the first, `#` comments) in 2D.
     *
     * Closedness is checked on load (every edge shared by exactly two
     * facets; 2D: the polyline returns to its start), since inside/outside
     * of an open surface is undefined. The signed distance uses a bucket
     * grid: distances within `band` of the surface are exact, beyond it only
     * the sign (ray-crossing parity along +x) is computed.
     */
    template <int dim>
    class SurfaceMesh
    {
    public:
      /// A facet: a triangle's corners (3D), a segment's ends (2D) [m].
      using Facet = std::array<Vec<dim>, dim>;

      /**
       * Load @p file, scale and translate it [m].
       * @param band distance up to which distance() is exact [m]
       * @throws sphcast::InputError if unreadable, empty or not closed
       *   (parameter: @p parameter)
       */
      SurfaceMesh(const std::string &file,
                  double             scale,
                  const Vec<dim>    &translation,
                  double             band,
                  const std::string &input_file,
                  const std::string &parameter);

      /// Signed distance, negative inside [m]; beyond the band, ±(band + |
      /// distance to the bounding box|) with the right sign.
      double
      signed_distance(const Vec<dim> &x) const;

      /// Inside test (parity of crossings of the ray along +x).
      bool
      inside(const Vec<dim> &x) const;

      /// Bounding box [m].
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

      /// Number of facets (triangles, segments).
      std::size_t
      n_facets() const
      {
        return facets.size();
      }

      /// Facet @p i, as loaded (scaled and translated) [m].
      const Facet &
      facet(const std::size_t i) const
      {
        return facets[i];
      }

      /// Enclosed volume [m^3] (area [m^2] in 2D), by the divergence theorem.
      double
      enclosed_volume() const;

      /**
       * A lattice origin o [m] for spacing @p dp such that the lattice
       * `o + (i + 1/2) dp` puts the surface's axis-aligned facets half a
       * spacing from the nearest particles, as dummy-particle walls want.
       * Per direction d, the facets normal to d vote for their coordinate
       * modulo dp with their area (length in 2D); the best-supported residue
       * wins (the smallest on a tie), and the bounding box's lower corner
       * serves where no facet is normal to d. (The lower corner alone is off as
       * soon as a slanted facet sets the box: the gravity plate's pouring cup
       * put the lattice 1 mm off every wall at dp = 2.5 mm and lost 4.4 % of
       * the cavity's particles.)
       */
      Vec<dim>
      aligned_lattice_origin(double dp) const;

    private:
      std::vector<Facet> facets;
      Vec<dim>           lower_, upper_;
      double             band_;

      // Distance buckets: cubic cells of edge `cell`, facets listed in every
      // cell their bounding box (grown by band) touches.
      double                             cell;
      std::array<int, dim>               n_cells{};
      std::vector<std::vector<unsigned>> buckets;
      // Ray buckets: facets by the cell of their extent across x.
      std::array<int, dim>               n_ray{};
      std::vector<std::vector<unsigned>> ray_buckets;

      void
      build_buckets();
      double
      unsigned_distance(const Vec<dim> &x, double limit) const;
    };
  } // namespace sph
} // namespace sphcast

#endif
