// GoogleTest main of the deal.II-free suites. Tests run one OpenMP thread
// (SPHCAST_TEST_THREADS overrides): ctest runs suites side by side, and
// OpenMP threads spin-waiting on an oversubscribed machine make small scenes
// ten times slower. Results are reproducible for a given thread count.
#include <cstdlib>
#include <gtest/gtest.h>
#include <omp.h>

int
main(int argc, char **argv)
{
  const char *threads = std::getenv("SPHCAST_TEST_THREADS");
  omp_set_num_threads(threads ? std::atoi(threads) : 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
