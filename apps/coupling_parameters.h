#ifndef sphcast_apps_coupling_parameters_h
#define sphcast_apps_coupling_parameters_h

#include <deal.II/base/parameter_handler.h>
#include <sphcast/coupling/melt_mould_coupling.h>
#include <sphcast/fem/mould_settings.h>
#include <sphcast/sph/scene_settings.h>
#include <string>

namespace sphcast
{
  /**
   * Declare `subsection Coupling` and `Mould/Enabled` for `sphcast run`:
   * whether the scene has an FEM mould, the sub-cycling K, the interfacial
   * heat-transfer coefficient and the coupling scheme (`Scheme`,
   * `Relaxation`, `Max iterations`, `Tolerance`).
   */
  void
  declare_coupling_parameters(dealii::ParameterHandler &prm);

  /// Whether the run case has a mould (`Mould/Enabled`).
  bool
  mould_enabled(dealii::ParameterHandler &prm);

  /**
   * Read `subsection Coupling`; throws InputError(file, "Coupling/...", ...)
   * for a malformed heat-transfer table or relaxation/tolerance <= 0.
   */
  coupling::CouplingSettings
  parse_coupling_parameters(dealii::ParameterHandler &prm,
                            const std::string        &file);

  /**
   * Check the coupling against the scene and the mould it couples: the
   * implicit scheme needs a mould without adaptive refinement (its
   * iterations roll the mould back to a snapshot); any scene, flowing or
   * at rest, will do.
   * Throws InputError(file, "Coupling/Scheme", ...). Call before building
   * coupling::MeltMouldCoupling (which checks the same with
   * std::invalid_argument).
   */
  void
  check_coupling_settings(const coupling::CouplingSettings &coupling,
                          const sph::SceneSettings         &scene,
                          const fem::MouldSettings         &mould,
                          const std::string                &file);
} // namespace sphcast

#endif
