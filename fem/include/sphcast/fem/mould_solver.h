#ifndef sphcast_fem_mould_solver_h
#define sphcast_fem_mould_solver_h

#include <array>
#include <functional>
#include <memory>
#include <mpi.h>
#include <sphcast/common/state_archive.h>
#include <sphcast/fem/mould_settings.h>
#include <string>
#include <vector>

namespace sphcast
{
  namespace fem
  {
    /**
     * Heat conduction in the mould, rho c_p(T) dT/dt = div(k(T) grad T), by
     * Lagrange finite elements on a distributed mesh (deal.II, PETSc, CG with
     * BoomerAMG), integrated in time by the theta scheme or SUNDIALS ARKODE.
     *
     * The theta scheme is written for the specific energy e(T) (the integral
     * of c_p), rho (e(T^{n+1}) - e(T^n))/dt = div(k grad T^theta), and
     * iterated to convergence each step, so that the change of stored energy
     * equals the heat that crossed the boundary to solver tolerance even with
     * temperature-dependent c_p. The capacity term, e(T) and the stored
     * energy share one quadrature: by default nodal Gauss-Lobatto points
     * (a lumped, diagonal capacity matrix, which does not undershoot next to
     * a sudden surface load), or Gauss points (MouldSettings::mass_matrix).
     *
     * All members are collective over the communicator.
     */
    template <int dim>
    class MouldSolver
    {
    public:
      /// A position or vector in space [m].
      using Point = std::array<double, dim>;

      /**
       * Read or generate the mesh, assign materials and boundary conditions,
       * distribute the degrees of freedom and set the initial temperature.
       * Throws sphcast::InputError for mesh problems (missing or unreadable
       * file, a group the input names that the mesh lacks, a probe outside
       * the mould). @p comm: the MPI communicator.
       */
      MouldSolver(const MouldSettings &settings, MPI_Comm comm);

      /// Release the PETSc and deal.II objects.
      ~MouldSolver();

      MouldSolver(const MouldSolver &) = delete;
      MouldSolver &
      operator=(const MouldSolver &) = delete;

      /// Advance by one step of @p dt [s] (ARKODE may sub-step inside).
      void
      advance(const double dt);

      /// Simulated time [s].
      double
      time() const;

      /// Number of degrees of freedom (global).
      unsigned long
      n_dofs() const;

      /// Number of active cells (global).
      unsigned long
      n_cells() const;

      /**
       * Stored energy, the integral of rho e(T) over the mould with e
       * relative to 0 °C [J] (per metre depth in 2D).
       */
      double
      stored_energy() const;

      /**
       * Change of the stored energy in the last advance() [J] (per metre
       * depth in 2D), summed directly as the integral of rho (e(T^{n+1}) -
       * e(T^n)), each point's change integrated over its own interval: a sum
       * of small differences, not the difference of two stored_energy()
       * values of the size of the whole content, so that a per-step ledger
       * keeps its digits when little heat flows (first contact). Excludes
       * refinement_energy_change(); 0 before the first step.
       */
      double
      last_stored_energy_change() const;

      /**
       * Heat that entered through all boundaries since t = 0 [J] (per metre
       * depth in 2D), including what set_interface_heat() deposited and the
       * reaction heat of prescribed-temperature boundaries.
       */
      double
      boundary_heat_inflow() const;

      /// Heat released by set_heat_source() since t = 0 [J].
      double
      source_heat() const;

      /**
       * Change of stored energy caused by moving the solution to a refined
       * mesh (adaptive refinement) since t = 0 [J]: interpolation is not
       * conservative, so the ledger reads stored_energy() - E(0) =
       * boundary_heat_inflow() + source_heat() + refinement_energy_change().
       */
      double
      refinement_energy_change() const;

      /// CG iterations of the last linear solve.
      unsigned int
      last_linear_iterations() const;

      /// Newton/Picard iterations of the last theta step (ARKODE: steps).
      unsigned int
      last_nonlinear_iterations() const;

      // --- coupling interface ---

      /**
       * Interface points on the cavity boundaries (face quadrature points):
       * positions [m]. Built once; every rank holds all points, in an order
       * that does not depend on the partition.
       */
      const std::vector<Point> &
      interface_points() const;

      /// Outward unit normals of the mould at the interface points (pointing
      /// into the cavity).
      const std::vector<Point> &
      interface_normals() const;

      /// Area weights [m^2] (per metre depth in 2D); they sum to the cavity
      /// area.
      const std::vector<double> &
      interface_weights() const;

      /// Mould temperature [K] at each interface point.
      std::vector<double>
      interface_temperatures() const;

      /**
       * Heat [J] entering the mould through each interface point during the
       * next advance(dt). It is deposited as a boundary load whose assembled
       * entries sum to the total exactly (to round-off), and replaces the
       * cavity condition for that step only.
       */
      void
      set_interface_heat(const std::vector<double> &heat_joules);

      /**
       * Points where the coupling reads the mould (e.g. the wall particles
       * that stand for the mould next to the melt) [m]. A point inside the
       * mould is evaluated where it lies; one outside (a wall particle a
       * fraction of a spacing beyond the mesh) at the nearest point of the
       * nearest cell. Same on every rank; collective. Returns the indices
       * of the points that lie outside the mesh.
       */
      std::vector<unsigned int>
      set_sample_points(const std::vector<Point> &points);

      /// Mould temperature [K] at the sample points (current solution).
      std::vector<double>
      sample_temperatures() const;

      /// Thermal conductivity k(T) [W/(m K)] of the mould at the sample
      /// points (the material there, at the current temperature).
      std::vector<double>
      sample_conductivities() const;

      /**
       * Temperature change [K] at each sample point that the interface heat
       * @p heat_joules [J] (per interface point, as set_interface_heat()
       * takes it) causes by itself in a step of the last advance()'s
       * length: the last step's linear system (the theta scheme's Jacobian,
       * its AMG preconditioner reused) solved for that load alone, every
       * other boundary condition homogeneous. The coupling measures with it
       * how strongly the mould answers the melt within one coupling step
       * (docs/model.md, Sub-stepping). CG stops at @p relative_tolerance of
       * the load's norm (0: the solver's own `Linear tolerance`); the
       * coupling needs the response to a few digits only. Empty with
       * ARKODE, before the first step and after a restart or a refinement,
       * until the next step. Collective.
       */
      std::vector<double>
      sample_response(const std::vector<double> &heat_joules,
                      double                     relative_tolerance = 0.);

      // --- probes and output ---

      /// Temperatures at the probe points [K].
      std::vector<double>
      probe_temperatures() const;

      /// Names of the probes, in the order of probe_temperatures().
      std::vector<std::string>
      probe_names() const;

      /**
       * Write the mould temperature (K and °C), material and partition for
       * ParaView into @p directory as `mould_NNNNN` (.vtu per rank, .pvtu
       * record with more than one rank), each file written to a temporary
       * name and renamed. Returns the record's file name (no directory).
       */
      std::string
      write_output(const std::string &directory,
                   const unsigned int index) const;

      // --- verification hooks ---

      /// Replace the temperature field by the interpolant of @p T [K].
      void
      set_temperature(const std::function<double(const Point &)> &T);

      /**
       * A volumetric heat source q(x, t) [W/m^3] (manufactured solutions,
       * exothermic inserts); applied at the same theta weighting as fluxes.
       */
      void
      set_heat_source(const std::function<double(const Point &, double)> &q);

      /// L2 norm of T_h - @p exact over the mould [K m^(dim/2)].
      double
      l2_error(const std::function<double(const Point &)> &exact) const;

      // --- checkpoint and restart ---

      /**
       * Store the solver's state under "fem/...": the temperature at every
       * degree of freedom in global numbering ("fem/temperature" [K],
       * gathered from all ranks, so every rank's archive holds it all), the
       * clock and step count, the heat accumulators behind
       * boundary_heat_inflow(), source_heat() and
       * refinement_energy_change(), a pending interface heat, and the die
       * cycling phase (a function of the clock). Collective. Needs a fixed
       * mesh (no adaptive refinement: the archive holds no mesh).
       */
      void
      save_state(StateArchive &archive) const;

      /**
       * Restore what save_state() stored, into a solver built from the
       * same settings on as many ranks. The theta scheme then continues
       * bitwise (its matrix and preconditioner are rebuilt from the same
       * data); ARKODE restarts its integrator, as it does after every
       * coupling step anyway. Collective; throws sphcast::InputError-free
       * std::runtime_error for a state of another mould.
       */
      void
      load_state(const StateArchive &archive);

    private:
      class Impl;
      std::unique_ptr<Impl> impl;
    };
  } // namespace fem
} // namespace sphcast

#endif
