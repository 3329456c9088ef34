#ifndef sphcast_apps_case_input_h
#define sphcast_apps_case_input_h

#include "command_line.h"

#include <deal.II/base/parameter_handler.h>
#include <string>

namespace sphcast
{
  /// Which sub-command a parameter set is for.
  enum class CaseKind
  {
    run,
    mould
  };

  /**
   * Declare every parameter of a `run` or `mould` case: the common sections
   * (Dimension, Case name, Time, Output) and each module's own.
   */
  void
  declare_case_parameters(dealii::ParameterHandler &prm, CaseKind kind);

  /**
   * Read @p file (`.prm`, or `.json` in deal.II's JSON layout) into @p prm
   * and apply the command line's `--set` overrides. Every failure (missing
   * file, unknown parameter, value out of its Patterns range) becomes one
   * InputError naming the file and the parameter.
   */
  void
  read_case_file(dealii::ParameterHandler &prm,
                 const std::string        &file,
                 const CommandLine        &command_line);
  /**
   * The common start of `sphcast run` and `sphcast mould`: check that the
   * command line names exactly one case file, declare the parameters of
   * @p kind and read the file with the command line's overrides. Returns
   * the file name.
   */
  std::string
  read_case(dealii::ParameterHandler &prm,
            const CommandLine        &command_line,
            CaseKind                  kind);

  /// Where a run writes: --output, else Output/Directory, else
  /// results/<Case name>.
  std::string
  output_directory(dealii::ParameterHandler &prm,
                   const CommandLine        &command_line);
} // namespace sphcast

#endif
