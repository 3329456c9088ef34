# sphcast_sph: the SPH melt. Never includes deal.II, so it compiles in seconds.
file(GLOB SPHCAST_SPH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
add_library(sphcast_sph STATIC ${SPHCAST_SPH_SOURCES})
target_include_directories(sphcast_sph PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(sphcast_sph PUBLIC sphcast_common Eigen3::Eigen OpenMP::OpenMP_CXX)
# SUNDIALS only inside (the implicit heat step's GMRES): no public header
# includes it.
target_include_directories(sphcast_sph PRIVATE ${SPHCAST_SUNDIALS_INCLUDE_DIR})
target_link_libraries(sphcast_sph PRIVATE ${SPHCAST_SUNDIALS_LIBRARIES})
sphcast_sph_flags(sphcast_sph)
