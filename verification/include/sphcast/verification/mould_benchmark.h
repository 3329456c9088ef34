#ifndef sphcast_fem_mould_benchmark_h
#define sphcast_fem_mould_benchmark_h

#include <vector>

namespace sphcast
{
  namespace fem
  {
    /// One row of the mould solver benchmark.
    struct MouldBenchRow
    {
      /// Space dimension.
      int dim;
      /// Degrees of freedom.
      unsigned long n_dofs;
      /// Wall time per backward-Euler step (assembly, AMG setup, CG) [s].
      double seconds_per_step;
      /// CG iterations of the last step.
      unsigned int cg_iterations;
    };

    /**
     * Time steps of a sand mould with a box cavity (nonlinear silica sand,
     * melt contact in the cavity, convection and radiation outside) on
     * MPI_COMM_WORLD, one row per entry of @p refinements (global refinements
     * of a 4 x 2 (x 2) coarse block).
     */
    std::vector<MouldBenchRow>
    benchmark_mould(const int dim, const std::vector<unsigned> &refinements);
  } // namespace fem
} // namespace sphcast

#endif
