// The checkpoint schedule and writing of `sphcast run`.
#include "run_checkpointer.h"

#include "checkpoint_file.h"
#include "run_checkpoint.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

namespace sphcast
{
  template <int dim>
  RunCheckpointer<dim>::RunCheckpointer(const dealii::ParameterHandler &prm,
                                        const std::string         &case_file,
                                        const CheckpointSchedule  &schedule,
                                        const CastingProblem<dim> &problem,
                                        const RunMonitor<dim>     &monitor,
                                        const std::string &output_directory)
    : prm(prm)
    , case_file(case_file)
    , schedule(schedule)
    , problem(problem)
    , monitor(monitor)
    , directory(run_checkpoint::directory_in(output_directory))
    , file(run_checkpoint::file_in(output_directory))
    , next_time(
        schedule.interval > 0. ?
          schedule.interval *
            (std::floor(problem.time() / schedule.interval + 1e-9) + 1.) :
          std::numeric_limits<double>::infinity())
    , last_time(std::numeric_limits<double>::quiet_NaN())
    , last_file(file)
  {}



  template <int dim>
  void
  RunCheckpointer<dim>::restarted_from(const std::string &restart_file)
  {
    last_file = restart_file;
    last_time = problem.time();
    last_step = monitor.n_loop_steps();
  }



  template <int dim>
  void
  RunCheckpointer<dim>::after_step(const double end_time, const double wall)
  {
    const double        t     = problem.time();
    const unsigned long steps = monitor.n_loop_steps();
    const bool          due   = t >= next_time * (1. - 1e-12) ||
                     (schedule.step_interval > 0 &&
                      steps - last_step >=
                        static_cast<unsigned long>(schedule.step_interval)) ||
                     (schedule.wall_interval > 0. &&
                      wall - last_wall >= schedule.wall_interval);
    if (due && t < end_time * (1. - 1e-12))
      {
        write(wall);
        while (next_time <= t * (1. + 1e-12))
          next_time += schedule.interval;
      }
  }



  template <int dim>
  void
  RunCheckpointer<dim>::write(const double wall)
  {
    std::filesystem::create_directories(directory);
    StateArchive a;
    problem.save_state(a);
    a.put_text("run/format", run_checkpoint::format);
    a.put_text("run/parameters", run_checkpoint::parameter_text(prm));
    {
      std::ostringstream prm_text;
      prm.print_parameters(prm_text, dealii::ParameterHandler::ShortPRM);
      a.put_text("run/parameters_prm", prm_text.str());
    }
    a.put_text("run/case_file", case_file);
    monitor.save_state(a, wall);
    write_state_file(file, a);
    last_file = file;
    last_time = problem.time();
    last_step = monitor.n_loop_steps();
    last_wall = wall;
  }



  template <int dim>
  std::string
  RunCheckpointer<dim>::failure_note() const
  {
    if (std::isnan(last_time))
      return "; no checkpoint was written";
    return "; the last good checkpoint is " + last_file +
           " (t = " + std::to_string(last_time) +
           " s; continue with --restart " +
           run_checkpoint::run_directory_of(last_file) + ")";
  }



  template class RunCheckpointer<2>;
  template class RunCheckpointer<3>;
} // namespace sphcast
