// The assembly of a casting problem from a parsed case: simulation, heat
// module, mould and coupling.
#include "casting_problem.h"

#include "coupling_parameters.h"
#include "heat_parameters.h"
#include "sph_parameters.h"

#include <sphcast/common/input_error.h>

namespace sphcast
{
  template <int dim>
  CastingProblem<dim>::CastingProblem(dealii::ParameterHandler    &prm,
                                      const std::string           &file,
                                      const CastingProblemOptions &options)
  {
    // Every setting is read and checked before anything is built.
    scene           = parse_sph_parameters(prm, file);
    scene.dimension = dim;
    if (options.n_threads > 0)
      scene.n_threads = options.n_threads;
    if (options.max_time_step > 0 &&
        (scene.max_time_step <= 0 ||
         options.max_time_step < scene.max_time_step))
      scene.max_time_step = options.max_time_step;

    heat_settings_     = parse_heat_parameters(prm, file);
    scene.heat_enabled = heat_settings_.enabled;
    scene.solidification_enabled =
      heat_settings_.enabled && heat_settings_.solidification.enabled;
    const bool with_mould = mould_enabled(prm);
    if (with_mould && !heat_settings_.enabled)
      throw InputError(file,
                       "Mould/Enabled",
                       "a mould exchanges heat with the melt, so it needs "
                       "Heat/Enabled = true",
                       "Mould/Enabled = false, or Heat/Enabled = true");
    coupling_settings_ = parse_coupling_parameters(prm, file);
    if (with_mould)
      {
        mould_settings_ = fem::parse_mould_parameters(prm, file, false);
        check_coupling_settings(coupling_settings_,
                                scene,
                                mould_settings_,
                                file);
        // The coupling runs the SPH side whole on one process.
        if (dealii::Utilities::MPI::n_mpi_processes(options.mpi_communicator) >
            1)
          throw InputError(file,
                           "Mould/Enabled",
                           "a coupled run is serial in MPI for now (its "
                           "SPH side uses threads: --threads N)",
                           "one MPI process; `sphcast mould` runs on many");
      }

    sim = std::make_unique<sph::Simulation<dim>>(scene);
    if (heat_settings_.enabled)
      {
        heat = std::make_shared<sph::HeatPhysicsModule<dim>>(heat_settings_);
        // The coupling makes the mould walls ThermalWallType::coupled: it is
        // the only path between melt and mould.
        sim->add_module(heat);
      }
    if (with_mould)
      {
        mould_solver =
          std::make_unique<fem::MouldSolver<dim>>(mould_settings_,
                                                  options.mpi_communicator);
        coupler = std::make_unique<coupling::MeltMouldCoupling<dim>>(
          *sim, heat, *mould_solver, coupling_settings_, &mould_settings_);
      }
  }



  template <int dim>
  void
  CastingProblem<dim>::step(const double until)
  {
    if (coupler)
      coupler->step(until);
    else
      sim->step();
  }



  template <int dim>
  void
  CastingProblem<dim>::save_state(StateArchive &archive) const
  {
    sim->save_state(archive);
    if (mould_solver)
      mould_solver->save_state(archive);
    if (coupler)
      coupler->save_state(archive);
  }



  template <int dim>
  void
  CastingProblem<dim>::load_state(const StateArchive &archive)
  {
    sim->load_state(archive);
    if (mould_solver)
      mould_solver->load_state(archive);
    if (coupler)
      coupler->load_state(archive);
  }



  template class CastingProblem<2>;
  template class CastingProblem<3>;
} // namespace sphcast
