#ifndef sphcast_apps_coupling_parameters_h
#define sphcast_apps_coupling_parameters_h

#include <sphcast/coupling/melt_mould_coupling.h>

#include <deal.II/base/parameter_handler.h>

#include <string>

namespace sphcast
{
  /**
   * Declare `subsection Coupling` and `Mould/Enabled` for `sphcast run`:
   * whether the scene has an FEM mould, the sub-cycling K and the
   * interfacial heat-transfer coefficient.
   */
  void
  declare_coupling_parameters(dealii::ParameterHandler &prm);

  /// Whether the run case has a mould (`Mould/Enabled`).
  bool
  mould_enabled(dealii::ParameterHandler &prm);

  /**
   * Read `subsection Coupling`; throws InputError(file, "Coupling/...", ...)
   * for a malformed heat-transfer table.
   */
  coupling::CouplingSettings
  parse_coupling_parameters(dealii::ParameterHandler &prm,
                            const std::string        &file);
} // namespace sphcast

#endif
