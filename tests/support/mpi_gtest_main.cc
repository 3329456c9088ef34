// GoogleTest main for suites that use deal.II, PETSc or MPI: MPI (and PETSc,
// through deal.II) must be initialised once around all tests.
#include <cstdlib>
#include <deal.II/base/mpi.h>
#include <gtest/gtest.h>
#include <omp.h>

int
main(int argc, char **argv)
{
  // One thread per process unless asked otherwise: see sph_gtest_main.cc.
  const char *threads = std::getenv("SPHCAST_TEST_THREADS");
  omp_set_num_threads(threads ? std::atoi(threads) : 1);
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  // Under mpirun only rank 0 reports, so the output stays readable.
  if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) != 0)
    {
      auto &listeners = ::testing::UnitTest::GetInstance()->listeners();
      delete listeners.Release(listeners.default_result_printer());
    }
  return RUN_ALL_TESTS();
}
