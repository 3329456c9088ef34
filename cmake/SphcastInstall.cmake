# `cmake --install build [--prefix DIR]`: the sphcast command, the libraries
# (common, sph, fem, coupling), their headers, and an exported CMake package
# so that another project can write
#   find_package(sphcast REQUIRED)
#   target_link_libraries(my_tool PRIVATE sphcast::sph sphcast::coupling)
# The package finds the same dependencies again (deal.II, Eigen, OpenMP, MPI,
# nlohmann-json) in its config file; see tests/install/ for a consumer.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(_sphcast_libraries sphcast_common sphcast_sph sphcast_fem sphcast_coupling)
foreach(_lib ${_sphcast_libraries})
  string(REPLACE "sphcast_" "" _short ${_lib})
  set_target_properties(${_lib} PROPERTIES EXPORT_NAME ${_short})
endforeach()

install(TARGETS ${_sphcast_libraries}
        EXPORT sphcastTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
if(TARGET sphcast)
  install(TARGETS sphcast RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

foreach(_module common sph fem coupling)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${_module}/include/
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
          FILES_MATCHING PATTERN "*.h")
endforeach()

set(_sphcast_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/sphcast)
install(EXPORT sphcastTargets
        NAMESPACE sphcast::
        DESTINATION ${_sphcast_cmake_dir})
configure_package_config_file(
  ${PROJECT_SOURCE_DIR}/cmake/sphcastConfig.cmake.in
  ${PROJECT_BINARY_DIR}/sphcastConfig.cmake
  INSTALL_DESTINATION ${_sphcast_cmake_dir})
write_basic_package_version_file(
  ${PROJECT_BINARY_DIR}/sphcastConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/sphcastConfig.cmake
              ${PROJECT_BINARY_DIR}/sphcastConfigVersion.cmake
        DESTINATION ${_sphcast_cmake_dir})
# The input cases and reference data, so an installed sphcast has its
# examples beside it.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/input/ DESTINATION ${CMAKE_INSTALL_DATADIR}/sphcast/input)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/sphcast/data)
