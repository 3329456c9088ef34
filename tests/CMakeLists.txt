# GoogleTest suites under ctest, one executable per module; every TEST is its
# own ctest entry. MPI suites run under `mpirun -np 2`.
#
# Labels: `unit` for the quick checks (`ctest -L unit`, all of them together
# in about a minute on two cores), `regression` for the tests that run whole
# scenes or cases for many steps (the lists below, gtest filter patterns per
# executable; a new test that takes more than a few seconds belongs there).
include(GoogleTest)

set(SPHCAST_REGRESSION_sphcast_sph_tests
  "FlowChannel.*:FlowDamBreak.*:FlowScene.ClosedTankEnergyNeverGrows:FlowScene.HydrostaticColumn2D*:"
  "FlowScene.WallContactMonaghan1994KeepsMeltOffTheFirstWallRow:FlowSolidification.*:"
  "FreeSurfaceHistory.TwoFrontsMeetWhereAndWhenTheyCollide:FreeSurfaceHistory.ColderFrontKeepsItsStateAtTheMeeting:"
  "FlowVariableSmoothing.ClosedTankEnergyNeverGrows:FlowVariableSmoothing.MomentumConservedInAPeriodicBox:"
  "GeometrySurface.FillFractionAndProbeArrival:GeometrySurface.InletFilledCavityReachesFullFrozenMeltCounts:"
  "GeometrySurface.PouredCavityAtRestHoldsItsSitesByDefault:GeometrySurface.PouredMeltKeepsItsVolumeByDefault:"
  "HeatConductionCompositeWall.*:HeatRateHold.*:"
  "HeatConductionSlab.ConvergenceOrder:ProbeSet.SettledColumnOnWallSensorsAndGauge:"
  "SolidificationHardCases.OneKelvinFreezingRangeDoesNotOscillate:"
  "SolidificationStefan.OnePhaseFrontWithinThreePercent")
set(SPHCAST_REGRESSION_sphcast_fem_tests
  "MouldAccuracy.HalfSpacesInContact:MouldAccuracy.SlabMatchesSeriesSolution*:"
  "MouldAccuracy.TransientSpaceOrderLumpedAndConsistent:MouldLedger.ArkodeWithoutPrescribedTemperatures")
set(SPHCAST_REGRESSION_sphcast_app_tests
  "ImplicitCoupling.FlowingSceneConverges:Input/*:LobovskyCase.*:PouredVolume.*:Restart.*:RunCases.*:"
  "Verification.Coupled*:"
  "UserGuide.ShortPourFillsTheStepAndHeatsTheMould:PrepareCommand.SmallPlateFromItsStlToASolidCasting:"
  "PrepareCommand.PreparedDieCyclesTowardsItsPeriodicState")

set(SPHCAST_TEST_ENV "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_btl_vader_single_copy_mechanism=none;OMP_NUM_THREADS=1")

# sphcast_add_gtest(NAME DIR LIBS... [DEALII] [MPI_RANKS n])
function(sphcast_add_gtest name dir)
  cmake_parse_arguments(ARG "DEALII" "MPI_RANKS" "LIBS" ${ARGN})
  file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cc)
  if(NOT _sources)
    return()
  endif()
  foreach(_lib ${ARG_LIBS})
    if(NOT TARGET ${_lib})
      message(STATUS "${name}: ${_lib} is not built, skipping")
      return()
    endif()
  endforeach()
  if(ARG_DEALII)
    list(APPEND _sources ${CMAKE_CURRENT_SOURCE_DIR}/support/mpi_gtest_main.cc)
    add_executable(${name} ${_sources})
    target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest OpenMP::OpenMP_CXX)
    sphcast_dealii_target(${name})
  else()
    list(APPEND _sources ${CMAKE_CURRENT_SOURCE_DIR}/support/sph_gtest_main.cc)
    add_executable(${name} ${_sources})
    target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest)
    sphcast_sph_flags(${name})
  endif()
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(${name} PRIVATE
    SPHCAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SPHCAST_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    SPHCAST_EXECUTABLE="$<$<TARGET_EXISTS:sphcast>:$<TARGET_FILE:sphcast>>"
    SPHCAST_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output")
  if(ARG_MPI_RANKS)
    add_test(NAME ${name}
             COMMAND ${SPHCAST_MPIEXEC} -np ${ARG_MPI_RANKS} --oversubscribe $<TARGET_FILE:${name}>)
    set_tests_properties(${name} PROPERTIES ENVIRONMENT "${SPHCAST_TEST_ENV}" PROCESSORS ${ARG_MPI_RANKS}
                         LABELS unit)
  else()
    # The thread count and MPI's root permission are set by the test mains
    # and the command runner (gtest_discover_tests cannot forward a list of
    # environment variables).
    string(JOIN "" _regression ${SPHCAST_REGRESSION_${name}})
    if(_regression)
      gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                           TEST_FILTER "${_regression}"
                           PROPERTIES LABELS regression)
      gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                           TEST_FILTER "-${_regression}"
                           PROPERTIES LABELS unit)
    else()
      gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
    endif()
  endif()
endfunction()

sphcast_add_gtest(sphcast_sph_tests sph LIBS sphcast_sph sphcast_verification_sph)
sphcast_add_gtest(sphcast_fem_tests fem DEALII LIBS sphcast_fem sphcast_common sphcast_verification_fem)
sphcast_add_gtest(sphcast_fem_mpi_tests fem_mpi DEALII MPI_RANKS 2 LIBS sphcast_fem sphcast_common sphcast_verification_fem)
sphcast_add_gtest(sphcast_coupling_tests coupling DEALII LIBS sphcast_coupling)
sphcast_add_gtest(sphcast_prepare_tests prepare DEALII LIBS sphcast_prepare)
if(TARGET sphcast_prepare_tests)
  # The STEP test writes its part with gmsh.
  target_include_directories(sphcast_prepare_tests SYSTEM PRIVATE ${SPHCAST_GMSH_INCLUDE_DIR})
  target_link_libraries(sphcast_prepare_tests PRIVATE ${SPHCAST_GMSH_LIBRARY})
endif()
sphcast_add_gtest(sphcast_app_tests app DEALII LIBS sphcast_app)
if(TARGET sphcast_app_tests)
  add_dependencies(sphcast_app_tests sphcast)
endif()

# `cmake --install` and a project that uses the installed package.
add_test(NAME Install.FindPackageConsumer
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/check_install.sh
                 ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/install_check)
set_tests_properties(Install.FindPackageConsumer PROPERTIES LABELS regression)
