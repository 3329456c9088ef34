# sphcast_fem: mould heat conduction with deal.II, behind a small facade
# (fem/include has no deal.II header). Few, fat translation units with a
# precompiled header, because each deal.II file costs ~13 s on two cores.
file(GLOB SPHCAST_FEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
if(NOT SPHCAST_FEM_SOURCES)
  # Only while the tree is being laid out: a module without sources is skipped.
  message(STATUS "fem/src has no sources yet; sphcast_fem is not built")
  return()
endif()
add_library(sphcast_fem STATIC ${SPHCAST_FEM_SOURCES})
target_include_directories(sphcast_fem
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
sphcast_dealii_target(sphcast_fem)
target_link_libraries(sphcast_fem PUBLIC sphcast_common MPI::MPI_CXX)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/fem_pch.h)
  target_precompile_headers(sphcast_fem PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/fem_pch.h)
endif()
