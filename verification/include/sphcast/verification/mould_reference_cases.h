#ifndef sphcast_fem_mould_reference_cases_h
#define sphcast_fem_mould_reference_cases_h

#include <mpi.h>

namespace sphcast
{
  namespace fem
  {
    /// Result of the manufactured-solution case.
    struct ManufacturedResult
    {
      /// L2 error of T [K m] (unit square: K).
      double l2_error = 0.;
      /// Degrees of freedom.
      unsigned long n_dofs = 0;
    };

    /**
     * Steady manufactured solution T = 300 K + 50 K sin(pi x) sin(pi y) on
     * the unit square (k = rho = c_p = 1, T = 300 K on the boundary, the
     * matching source), Q @p degree on @p n x @p n cells, reached by one
     * backward-Euler step of 1e8 s, on @p comm. Shared by the FEM tests
     * (tests/fem/mould_accuracy_test.cc) and `sphcast bench`.
     */
    ManufacturedResult
    manufactured_solution(unsigned int degree, unsigned int n, MPI_Comm comm);
  } // namespace fem
} // namespace sphcast

#endif
