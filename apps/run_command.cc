// `sphcast run CASE.prm`: an SPH scene, with the mould and the coupling when
// the case has a mould.
#include "case_input.h"
#include "casting_problem.h"
#include "commands.h"
#include "run_checkpoint.h"
#include "run_checkpointer.h"
#include "run_monitor.h"
#include "run_output.h"

#include <algorithm>
#include <cmath>
#include <deal.II/base/mpi.h>
#include <iostream>
#include <limits>
#include <sphcast/common/input_error.h>
#include <sphcast/common/progress.h>
#include <sphcast/common/section_timer.h>
#include <sphcast/common/state_archive.h>
#include <sstream>

namespace sphcast
{
  namespace
  {
    /// The Time and Output settings of a run case.
    struct RunSettings
    {
      /// Time/End time [s].
      double end_time = 0.;
      /// Time/Time step [s]: the largest SPH step.
      double max_step = 0.;
      /// Time/Stop when solid.
      bool stop_when_solid = false;
      /// When the series are written.
      RunOutputSchedule output;
      /// When checkpoints are written.
      CheckpointSchedule checkpoints;
    };

    RunSettings
    read_run_settings(dealii::ParameterHandler &prm)
    {
      RunSettings r;
      prm.enter_subsection("Time");
      r.end_time        = prm.get_double("End time");
      r.max_step        = prm.get_double("Time step");
      r.stop_when_solid = prm.get_bool("Stop when solid");
      prm.leave_subsection();
      prm.enter_subsection("Output");
      r.output.field_interval     = prm.get_double("Interval");
      r.output.rest_interval      = prm.get_double("Interval at rest");
      r.output.probe_interval     = prm.get_double("Probe interval");
      r.checkpoints.interval      = prm.get_double("Checkpoint interval");
      r.checkpoints.step_interval = prm.get_integer("Checkpoint step interval");
      r.checkpoints.wall_interval =
        prm.get_double("Checkpoint wall-clock interval");
      prm.leave_subsection();
      return r;
    }

    /// Load a restart's @p state into @p problem; the state of another
    /// scene is refused like other bad input, before the output directory
    /// is touched.
    template <int dim>
    void
    load_restart(CastingProblem<dim> &problem,
                 const StateArchive  &state,
                 const CommandLine   &cl)
    {
      try
        {
          problem.load_state(state);
        }
      catch (const std::exception &e)
        {
          throw InputError("command line",
                           "--restart " + cl.restart_directory,
                           std::string("the checkpoint does not fit this "
                                       "case: ") +
                             e.what(),
                           "a checkpoint of this case");
        }
    }

    /// The first line of the log: the scene (or where a restart resumes).
    template <int dim>
    void
    log_start(RunOutput                 &out,
              const CastingProblem<dim> &problem,
              const std::string         &file,
              const std::string         &restart_file)
    {
      const sph::Simulation<dim> &sim = problem.simulation();
      std::ostringstream          s;
      if (!restart_file.empty())
        {
          s << "sphcast run " << file << ": restart from " << restart_file
            << " at t = " << sim.time() << " s, step " << sim.n_steps()
            << "; output continues in " << out.directory();
          out.log(s.str());
          return;
        }
      s << "sphcast run " << file << ": " << dim << "D, "
        << sim.n_fluid_particles() << " fluid of "
        << sim.particles().n_particles()
        << " particles, dp = " << sim.particle_spacing()
        << " m, h = " << sim.smoothing_length()
        << " m, c0 = " << sim.sound_speed() << " m/s, output in "
        << out.directory();
      if (const auto *mould = problem.mould())
        s << "\n  mould: " << mould->n_cells() << " cells, " << mould->n_dofs()
          << " DoFs; " << problem.coupling()->n_mould_wall_particles()
          << " wall particles stand for it; K = "
          << (problem.coupling_settings().sph_steps_per_coupling_step > 0 ?
                std::to_string(
                  problem.coupling_settings().sph_steps_per_coupling_step) :
                (problem.coupling_settings().max_sph_steps_per_coupling_step >
                     0 ?
                   "auto, at most " +
                     std::to_string(problem.coupling_settings()
                                      .max_sph_steps_per_coupling_step) :
                   std::string("auto")));
      out.log(s.str());
    }

    /**
     * Tell @p estimator the phases of @p problem: a flow that ends at
     * Flow/End time leaves the melt at rest, stepping at the heat step
     * within the cap of Time/Time step and the Flow section, in coupling
     * steps of K such steps (at most Coupling/Maximum coupling step) with
     * a mould. The heat step is that of the melt as it is now; a cavity
     * still empty leaves the cap alone.
     */
    template <int dim>
    void
    tell_phases(ProgressEstimator         &estimator,
                const CastingProblem<dim> &problem)
    {
      const sph::SceneSettings &scene = problem.scene_settings();
      if (!scene.flow_enabled || !(scene.flow_end_time > 0.))
        return;
      estimator.set_phase_end(scene.flow_end_time);
      double dt = scene.max_time_step > 0. ?
                    scene.max_time_step :
                    std::numeric_limits<double>::infinity();
      if (const auto &heat = problem.heat_module())
        dt = std::min(
          dt, heat->solver().time_step_limit(problem.simulation().particles()));
      if (!std::isfinite(dt))
        return;
      double outer_dt = 0.;
      if (problem.coupling())
        {
          const auto &c = problem.coupling_settings();
          // Without a bound on K, the K the coupling has now.
          outer_dt =
            (c.sub_steps_at_most() > 0 ? c.sub_steps_at_most() :
                                         problem.coupling()->n_sub_steps()) *
            dt;
          if (c.max_coupling_step > 0.)
            outer_dt = std::min(outer_dt, c.max_coupling_step);
        }
      estimator.set_later_step(dt, outer_dt);
    }

    /// The wall time of this run's time loop spent in the work of whole
    /// coupling steps (the mould's solve, the exchange) [s]; 0 without a
    /// mould.
    template <int dim>
    double
    coupling_step_wall(const CastingProblem<dim> &problem)
    {
      double wall = 0.;
      if (problem.coupling())
        for (const auto &[name, seconds] : SectionTimer::totals())
          if (name == "fem_solve" || name == "coupling_exchange")
            wall += seconds;
      return wall;
    }

    template <int dim>
    int
    run_scene(dealii::ParameterHandler &prm,
              const CommandLine        &cl,
              const std::string        &file)
    {
      // Everything that can be wrong with the input is found before the
      // output directory exists. A restart reads its checkpoint and
      // compares the case before anything is built: a different physics
      // is refused with one line (exit 2).
      const RunSettings run = read_run_settings(prm);
      StateArchive      restart_state;
      std::string       restart_file;
      const bool        restarting = !cl.restart_directory.empty();
      if (restarting)
        restart_file =
          run_checkpoint::read(cl.restart_directory, prm, file, restart_state);
      CastingProblemOptions options;
      options.n_threads     = cl.threads;
      options.max_time_step = run.max_step;
      CastingProblem<dim> problem(prm, file, options);
      if (restarting)
        load_restart(problem, restart_state, cl);
      const sph::Simulation<dim> &sim = problem.simulation();

      const std::string case_name = prm.get("Case name");
      // A restart continues in the run's directory unless told otherwise.
      RunOutput out(restarting && cl.output_directory.empty() ?
                      run_checkpoint::run_directory_of(restart_file) :
                      output_directory(prm, cl),
                    case_name,
                    restarting);
      out.write_parameters(prm);
      log_start(out, problem, file, restart_file);

      RunMonitor<dim> monitor(problem, out, run.output, file, restarting);
      Progress        progress(run.end_time, case_name, std::cout);
      if (restarting)
        monitor.load_state(restart_state,
                           run_checkpoint::run_directory_of(restart_file));
      RunCheckpointer<dim> checkpoints(
        prm, file, run.checkpoints, problem, monitor, out.directory());
      if (restarting)
        {
          checkpoints.restarted_from(restart_file);
          restart_state.clear();
        }

      // The profile covers the time loop: what no section of the SPH step,
      // the coupling, the FEM or the output claims (health checks, ledger
      // rows in memory, progress) is "run_other".
      SectionTimer::reset();
      SectionTimer::Scope loop_timer("run_other");
      tell_phases(progress.estimator(), problem);
      progress.start(sim.time(), sim.n_steps(), monitor.n_loop_steps(), 0.);
      // The fill sequence: what the melt covers at the start, then after
      // every step.
      problem.simulation().record_fill_times();
      while (sim.time() < run.end_time * (1. - 1e-12))
        {
          const unsigned long steps_before = sim.n_steps();
          // While the melt flows, a coupling step whose K the coupling
          // chooses ends at the next probe row or field output, so that
          // the fill and the probes are taken on time (with a fixed K they
          // follow its steps). At rest the melt changes slowly: the rows
          // follow the coupling steps, which the probe interval would
          // otherwise cut to an SPH step or two at the explicit heat step.
          const bool chosen =
            problem.coupling() &&
            problem.coupling_settings().sph_steps_per_coupling_step == 0 &&
            problem.scene_settings().flow_active_at(sim.time());
          problem.step(chosen ?
                         std::min(run.end_time, monitor.next_sample_time()) :
                         run.end_time);
          problem.simulation().record_fill_times();
          progress.update(sim.time(),
                          sim.n_steps(),
                          monitor.n_loop_steps() + 1,
                          coupling_step_wall(problem));
          if (!monitor.after_step(steps_before))
            break;
          checkpoints.after_step(run.end_time, progress.elapsed());
          if (run.stop_when_solid && monitor.fully_solid())
            break;
          // The heat step of the melt at rest, as the cavity fills.
          if (monitor.n_loop_steps() % 100 == 0 &&
              sim.time() < problem.scene_settings().flow_end_time)
            tell_phases(progress.estimator(), problem);
        }
      // The final checkpoint holds the state before the final output rows,
      // as one inside the loop does: a restart from it with a later End
      // time continues as the longer run would have. A failed run keeps the
      // last good one (its own state is what failed).
      if (monitor.failure().empty())
        checkpoints.write(progress.elapsed());
      else
        monitor.add_failure_note(checkpoints.failure_note());
      progress.finish(sim.time(), sim.n_steps());
      loop_timer.switch_to(SectionTimer::section("output"));
      // The surface exposure up to the end (after the checkpoint, which
      // holds the state a longer run would have had here).
      problem.simulation().record_free_surface();
      monitor.finish();
      const double wall = monitor.wall_time_before() + progress.elapsed();
      monitor.write_summary(wall);
      if (!monitor.failure().empty())
        {
          out.log("sphcast: run stopped: " + monitor.failure());
          return 1;
        }
      std::ostringstream msg;
      msg << "done: " << sim.n_steps() << " steps in " << wall << " s ("
          << out.summary()["particle_steps_per_second"].get<double>()
          << " particle-steps/s); results in " << out.directory();
      out.log(msg.str());
      return 0;
    }
  } // namespace

  int
  run_scene_command(const CommandLine &cl)
  {
    dealii::ParameterHandler prm;
    const std::string        file = read_case(prm, cl, CaseKind::run);
    if (prm.get_integer("Dimension") == 2)
      return run_scene<2>(prm, cl, file);
    return run_scene<3>(prm, cl, file);
  }
} // namespace sphcast
