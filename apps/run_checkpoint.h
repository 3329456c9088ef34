#ifndef sphcast_apps_run_checkpoint_h
#define sphcast_apps_run_checkpoint_h

#include <deal.II/base/parameter_handler.h>
#include <sphcast/common/state_archive.h>
#include <string>

namespace sphcast
{
  /**
   * Checkpoints of `sphcast run`: OUTPUT/checkpoint/checkpoint.h5, a
   * StateArchive in HDF5 (write_state_file()) holding the simulation, its
   * modules, the mould, the coupling, the run's own loop state (output
   * schedule, CSV rows, peaks, milestones) and the case's complete
   * parameter set. `sphcast run CASE --restart DIR` reads it back.
   */
  namespace run_checkpoint
  {
    /// The checkpoint folder of the output directory @p output_directory.
    std::string
    directory_in(const std::string &output_directory);

    /// The checkpoint file of the output directory @p output_directory.
    std::string
    file_in(const std::string &output_directory);

    /**
     * The checkpoint file that `--restart @p restart` names: @p restart
     * may be a run's output directory, its checkpoint folder or the file
     * itself. Throws InputError("command line", "--restart ...") when
     * there is none.
     */
    std::string
    find(const std::string &restart);

    /// The output directory a checkpoint file belongs to (the folder above
    /// checkpoint/).
    std::string
    run_directory_of(const std::string &checkpoint_file);

    /// The complete parameter set of @p prm as stored in a checkpoint
    /// (deal.II's short JSON).
    std::string
    parameter_text(const dealii::ParameterHandler &prm);

    /**
     * Refuse a restart whose case differs from the checkpoint's in anything
     * that changes the physics: every parameter but Output/... (directory,
     * intervals, checkpoints) and Time/End time (a run may be extended)
     * must be the same. Throws InputError(@p case_file, PARAMETER, "differs
     * from the checkpoint's case ...").
     */
    void
    check_same_physics(const std::string              &saved_parameter_text,
                       const dealii::ParameterHandler &prm,
                       const std::string              &case_file,
                       const std::string              &checkpoint_file);

    /**
     * Read the checkpoint that `--restart @p restart` names (find()) into
     * @p state and refuse it, before anything is built or written, when it
     * is no checkpoint of `sphcast run` or its case differs from @p prm
     * (read from @p case_file) in the physics (check_same_physics()).
     * Returns the checkpoint file.
     * @throws sphcast::InputError("command line", "--restart ...") or
     *   InputError(@p case_file, PARAMETER, ...).
     */
    std::string
    read(const std::string              &restart,
         const dealii::ParameterHandler &prm,
         const std::string              &case_file,
         StateArchive                   &state);

    /// The format tag of a `sphcast run` checkpoint.
    inline const char *const format = "sphcast run checkpoint 1";
  } // namespace run_checkpoint
} // namespace sphcast

#endif
