#ifndef sphcast_apps_run_checkpointer_h
#define sphcast_apps_run_checkpointer_h

#include "casting_problem.h"
#include "run_monitor.h"

#include <deal.II/base/parameter_handler.h>
#include <string>

namespace sphcast
{
  /// When `sphcast run` writes checkpoints (the Output section).
  struct CheckpointSchedule
  {
    /// Every this much simulated time [s], on its multiples; 0: never.
    double interval = 0.;
    /// Every this many steps of the time loop; 0: never.
    long step_interval = 0;
    /// Every this much wall time [s]; 0: never.
    double wall_interval = 0.;
  };

  /**
   * The checkpoints of one `sphcast run`: when they are due, and writing
   * them (run_checkpoint::file_in() of the output directory) with the
   * state of the problem, the run's own state (RunMonitor) and the case's
   * parameters. Keeps the last good checkpoint, which a failed run names.
   */
  template <int dim>
  class RunCheckpointer
  {
  public:
    /**
     * Checkpoints of @p problem and @p monitor, read from @p case_file
     * with the parameters @p prm, into @p output_directory on
     * @p schedule. Construct it once the problem holds the state it
     * starts from (after a restart's load): simulated-time checkpoints
     * fall on the multiples of the interval after it.
     */
    RunCheckpointer(const dealii::ParameterHandler &prm,
                    const std::string              &case_file,
                    const CheckpointSchedule       &schedule,
                    const CastingProblem<dim>      &problem,
                    const RunMonitor<dim>          &monitor,
                    const std::string              &output_directory);

    /// The run continues from the checkpoint @p file (a restart): until
    /// this run writes one, it is the last good one.
    void
    restarted_from(const std::string &file);

    /**
     * After a step: write a checkpoint if one is due, unless the step
     * reached @p end_time [s] (the final checkpoint is write()'s).
     * @p wall [s] is this run's wall time so far.
     */
    void
    after_step(double end_time, double wall);

    /// Write a checkpoint now; @p wall [s] is this run's wall time so far.
    void
    write(double wall);

    /// "; the last good checkpoint is ... (continue with --restart ...)",
    /// or "; no checkpoint was written": what a failure message ends with.
    std::string
    failure_note() const;

  private:
    const dealii::ParameterHandler &prm;
    const std::string               case_file;
    const CheckpointSchedule        schedule;
    const CastingProblem<dim>      &problem;
    const RunMonitor<dim>          &monitor;
    const std::string               directory;
    const std::string               file;

    double        next_time;
    unsigned long last_step = 0;
    double        last_wall = 0.;
    double        last_time;
    std::string   last_file;
  };
} // namespace sphcast

#endif
