#ifndef sphcast_apps_sph_parameters_h
#define sphcast_apps_sph_parameters_h

#include <sphcast/sph/scene_settings.h>
#include <string>

namespace dealii
{
  class ParameterHandler;
}

namespace sphcast
{
  /**
   * Declare the SPH scene's top-level subsections: Geometry, Flow, Melt,
   * Inflow, Outflow, Probes. Every entry carries its unit and range.
   * Lists of boxes and points are strings: a point is `x,y` (2D) or
   * `x,y,z`, a box `lower : upper`, list items are separated by `;`.
   */
  void
  declare_sph_parameters(dealii::ParameterHandler &prm);

  /**
   * Read and validate the sections declared by declare_sph_parameters() and
   * the top-level `Dimension`.
   * @throws sphcast::InputError(file, "Section/Name", message, allowed) on
   *   malformed lists, non-positive densities or spacings and contradictory
   *   settings.
   */
  sph::SceneSettings
  parse_sph_parameters(dealii::ParameterHandler &prm, const std::string &file);
} // namespace sphcast

#endif
