#ifndef sphcast_apps_leak_inspector_h
#define sphcast_apps_leak_inspector_h

#include <memory>
#include <sphcast/sph/geometry/scene_geometry.h>
#include <sphcast/sph/simulation.h>
#include <string>

namespace sphcast
{
  /**
   * The first particle whose state is not finite, as "particle ID
   * (index I): QUANTITY = VALUE", or empty when all are finite. A NaN must
   * stop a run with a diagnostic, not spread into the output.
   */
  template <int dim>
  std::string
  first_non_finite(const sph::Particles<dim> &particles);

  /**
   * Where the fluid particles that the simulation counts as leaked are.
   * The simulation counts a fluid particle more than half a spacing behind
   * a wall surface (or outside the domain) as leaked, but does not name
   * it; this rebuilds the scene geometry once (on the first count) and
   * applies the same test to find the deepest one.
   *
   * Half a spacing behind the surface is where the first row of dummy
   * wall particles sits: a melt particle squeezed in between them has not
   * left the mould, and WCSPH with Adami walls puts an isolated splash
   * particle there now and then (tests/sph/flow_scene_tests.cc, Jet50...,
   * issue 3). Beyond one spacing it has passed that row, which is a leak
   * by any reading: the run stops there (or outside the domain), and
   * counts the shallower ones as wall contacts.
   */
  template <int dim>
  class LeakInspector
  {
  public:
    /// Inspect @p simulation, whose scene was read from @p input_file
    /// (geometry files are found relative to it).
    LeakInspector(const sph::Simulation<dim> &simulation,
                  const std::string          &input_file);

    /// The deepest leaked fluid particle: depth behind the surface or
    /// beyond the domain [m] (0: none), its index, and whether it is
    /// outside the domain box.
    struct Worst
    {
      double      depth   = 0.;
      std::size_t index   = 0;
      bool        outside = false;
    };

    /// The deepest leaked fluid particle now.
    Worst
    find();

    /// "particle ID at (x, y) m, speed V m/s, D mm inside a wall".
    std::string
    describe(const Worst &w) const;

  private:
    const sph::Simulation<dim>              &sim;
    const std::string                        file;
    std::unique_ptr<sph::SceneGeometry<dim>> geometry;
    sph::Vec<dim>                            lo, hi;
  };
} // namespace sphcast

#endif
