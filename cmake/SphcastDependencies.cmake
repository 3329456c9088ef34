# Every dependency comes from a Debian package; a missing one stops the
# configuration with the package to install.

find_package(Eigen3 3.3 QUIET NO_MODULE)
if(NOT Eigen3_FOUND)
  message(FATAL_ERROR "sphcast needs Eigen 3 (Debian: apt-get install libeigen3-dev).")
endif()

find_package(GTest QUIET)
if(NOT GTest_FOUND)
  message(FATAL_ERROR "sphcast's tests need GoogleTest (Debian: apt-get install libgtest-dev).")
endif()

find_package(OpenMP QUIET COMPONENTS CXX)
if(NOT OpenMP_CXX_FOUND)
  message(FATAL_ERROR "sphcast needs OpenMP (part of g++; Debian: apt-get install g++).")
endif()

foreach(_feature PETSC P4EST SUNDIALS HDF5 MPI)
  if(NOT DEAL_II_WITH_${_feature})
    message(FATAL_ERROR
      "deal.II at ${DEAL_II_PATH} was built without ${_feature}; "
      "sphcast needs Debian's libdeal.ii-dev, which has it.")
  endif()
endforeach()

find_program(SPHCAST_MPIEXEC NAMES mpirun mpiexec)

# The implicit heat step solves its Newton systems with SUNDIALS' GMRES on
# a serial vector (libsundials-dev, which libdeal.ii-dev brings). Found by
# name: the deal.II-free SPH library links these three, not deal.II.
find_path(SPHCAST_SUNDIALS_INCLUDE_DIR sunlinsol/sunlinsol_spgmr.h)
find_library(SPHCAST_SUNDIALS_SPGMR sundials_sunlinsolspgmr)
find_library(SPHCAST_SUNDIALS_NVECSERIAL sundials_nvecserial)
find_library(SPHCAST_SUNDIALS_GENERIC sundials_generic)
if(NOT SPHCAST_SUNDIALS_INCLUDE_DIR OR NOT SPHCAST_SUNDIALS_SPGMR OR
   NOT SPHCAST_SUNDIALS_NVECSERIAL OR NOT SPHCAST_SUNDIALS_GENERIC)
  message(FATAL_ERROR "sphcast needs SUNDIALS' GMRES and serial vector (Debian: apt-get install libsundials-dev, which libdeal.ii-dev brings).")
endif()
set(SPHCAST_SUNDIALS_LIBRARIES ${SPHCAST_SUNDIALS_SPGMR}
  ${SPHCAST_SUNDIALS_NVECSERIAL} ${SPHCAST_SUNDIALS_GENERIC})

# Checkpoints are HDF5 files written with the C API. deal.II links the MPI
# build of HDF5; find the same one by name rather than through deal.II's
# include path, so that the dependency is visible and checked.
set(HDF5_PREFER_PARALLEL TRUE)
find_package(HDF5 QUIET COMPONENTS C)
if(NOT HDF5_FOUND)
  message(FATAL_ERROR "sphcast needs HDF5 (Debian: apt-get install libhdf5-openmpi-dev, which libdeal.ii-dev brings).")
endif()
if(NOT HDF5_IS_PARALLEL)
  message(FATAL_ERROR "sphcast needs the MPI build of HDF5 that deal.II uses (found a serial one: ${HDF5_INCLUDE_DIRS}).")
endif()

# Flags for the deal.II-free SPH code: it is the hot loop of every run.
# Optimisation only for the optimised builds: a Debug build stays debuggable.
function(sphcast_sph_flags target)
  target_compile_options(${target} PRIVATE -Wall -Wextra
    $<$<CONFIG:Release>:-O3> $<$<CONFIG:RelWithDebInfo>:-O2>)
  if(SPHCAST_NATIVE)
    target_compile_options(${target} PRIVATE -march=native)
  endif()
endfunction()

# deal.II's own DEAL_II_SETUP_TARGET uses the plain target_link_libraries
# signature, which CMake forbids mixing with PRIVATE/PUBLIC on one target; this
# does the same set-up with keywords. Flags stay PRIVATE, so the deal.II-free
# targets that link a deal.II library do not inherit them; only the link
# interface is PUBLIC.
# The imported deal.II targets carry the whole link interface (Trilinos,
# PETSc, SUNDIALS, ...); DEAL_II_SETUP_TARGET would include them on first use.
if(NOT DEAL_II_TARGET_CONFIG_INCLUDED)
  include(${DEAL_II_TARGET_CONFIG})
  set(DEAL_II_TARGET_CONFIG_INCLUDED TRUE)
endif()

function(sphcast_dealii_target target)
  if(CMAKE_BUILD_TYPE MATCHES "Debug")
    set(_build DEBUG)
  else()
    set(_build RELEASE)
  endif()
  target_include_directories(${target} SYSTEM PRIVATE ${DEAL_II_INCLUDE_DIRS})
  set(_flags "${DEAL_II_CXX_FLAGS} ${DEAL_II_CXX_FLAGS_${_build}}")
  separate_arguments(_flags)
  target_compile_options(${target} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:${_flags}>)
  target_compile_definitions(${target} PRIVATE
    ${DEAL_II_USER_DEFINITIONS} ${DEAL_II_USER_DEFINITIONS_${_build}})
  set_property(TARGET ${target} APPEND_STRING PROPERTY
    LINK_FLAGS " ${DEAL_II_LINKER_FLAGS} ${DEAL_II_LINKER_FLAGS_${_build}}")
  target_link_libraries(${target} PUBLIC ${DEAL_II_TARGET_${_build}})
endfunction()

# The fem facade passes MPI communicators, so its users need MPI's headers.
find_package(MPI QUIET COMPONENTS CXX)
if(NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "sphcast needs MPI (Debian: apt-get install libopenmpi-dev openmpi-bin).")
endif()

# `sphcast prepare` builds the mould around a part with the gmsh C++ API
# (Debian: libgmsh-dev, gmsh 4.8 with OpenCASCADE). No CMake package ships
# with it; found by name.
find_path(SPHCAST_GMSH_INCLUDE_DIR gmsh.h)
find_library(SPHCAST_GMSH_LIBRARY gmsh)
if(NOT SPHCAST_GMSH_INCLUDE_DIR OR NOT SPHCAST_GMSH_LIBRARY)
  message(FATAL_ERROR "sphcast needs the gmsh C++ API (Debian: apt-get install libgmsh-dev).")
endif()
