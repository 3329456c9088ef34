# sphcast_coupling: the melt-mould interface (flux law, energy ledger,
# sub-cycling). Talks to fem/ only through its facade.
file(GLOB SPHCAST_COUPLING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
if(NOT SPHCAST_COUPLING_SOURCES)
  # Only while the tree is being laid out: a module without sources is skipped.
  message(STATUS "coupling/src has no sources yet; sphcast_coupling is not built")
  return()
endif()
add_library(sphcast_coupling STATIC ${SPHCAST_COUPLING_SOURCES})
target_include_directories(sphcast_coupling PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(sphcast_coupling PUBLIC sphcast_sph sphcast_fem)
sphcast_sph_flags(sphcast_coupling)
