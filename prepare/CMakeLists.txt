# sphcast_prepare: from a part to a casting case. Builds the cavity (part and
# gating) and the mould around it with the gmsh C++ API (OpenCASCADE),
# meshes the mould in hexahedra for the FEM side, exports the cavity surface
# for the SPH side and writes a starter case. Reads its input with deal.II's
# ParameterHandler; no deal.II type in its headers.
file(GLOB SPHCAST_PREPARE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
add_library(sphcast_prepare STATIC ${SPHCAST_PREPARE_SOURCES})
target_include_directories(sphcast_prepare
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(sphcast_prepare SYSTEM PRIVATE ${SPHCAST_GMSH_INCLUDE_DIR})
target_link_libraries(sphcast_prepare PUBLIC sphcast_fem sphcast_sph sphcast_common PRIVATE ${SPHCAST_GMSH_LIBRARY})
sphcast_dealii_target(sphcast_prepare)
