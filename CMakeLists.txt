# sphcast: SPH melt, deal.II mould, interface heat-flux coupling.
cmake_minimum_required(VERSION 3.16)

# deal.II must be found before project() so that it can set the compiler and
# build type it was configured with.
find_package(deal.II 9.4 QUIET HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR} /usr)
if(NOT deal.II_FOUND)
  message(FATAL_ERROR
    "sphcast needs deal.II >= 9.4 (Debian: apt-get install libdeal.ii-dev). "
    "Run scripts/setup.sh, which installs every missing dependency.")
endif()
# deal.II ships Debug and Release; sphcast is a simulation code, so Release
# unless asked otherwise.
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE "Release" CACHE STRING "Debug or Release" FORCE)
endif()
deal_ii_initialize_cached_variables()

project(sphcast VERSION 0.1.0 LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_program(SPHCAST_CCACHE ccache)
if(SPHCAST_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${SPHCAST_CCACHE})
  message(STATUS "ccache: ${SPHCAST_CCACHE}")
endif()

include(cmake/SphcastDependencies.cmake)

# Off by default: a binary built with -march=native may not run on the
# machine next door (AVX-512 on the build host, none on the cluster node).
option(SPHCAST_NATIVE "Optimise the SPH kernels for this machine's CPU (-march=native)" OFF)

enable_testing()

add_subdirectory(common)
add_subdirectory(sph)
add_subdirectory(fem)
add_subdirectory(coupling)
add_subdirectory(prepare)
add_subdirectory(verification)
add_subdirectory(apps)
add_subdirectory(tests)

include(cmake/SphcastInstall.cmake)
