#ifndef sphcast_tests_openmp_team_h
#define sphcast_tests_openmp_team_h

#include <omp.h>

namespace sphcast
{
  namespace testing
  {
    /// The number of threads OpenMP gives a region that asks for @p n (fewer
    /// where OMP_THREAD_LIMIT, OMP_DYNAMIC or a build without OpenMP says
    /// so): a test of several threads means something only if it is @p n.
    inline int
    openmp_team_of(const int n)
    {
      int team = 0;
#pragma omp parallel num_threads(n)
      {
#pragma omp single
        team = omp_get_num_threads();
      }
      return team;
    }
  } // namespace testing
} // namespace sphcast

#endif
