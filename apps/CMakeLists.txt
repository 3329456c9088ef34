# The `sphcast` command: sub-commands, case input (deal.II ParameterHandler),
# output. Everything but main.cc goes into sphcast_app so that tests can call
# the same code.
if(NOT TARGET sphcast_fem OR NOT TARGET sphcast_coupling OR NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
  message(STATUS "apps: a module is missing; the sphcast command is not built")
  return()
endif()
file(GLOB SPHCAST_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(REMOVE_ITEM SPHCAST_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
add_library(sphcast_app STATIC ${SPHCAST_APP_SOURCES})
target_include_directories(sphcast_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sphcast_app PUBLIC sphcast_coupling sphcast_fem sphcast_sph sphcast_common
                                  sphcast_verification_sph sphcast_verification_fem sphcast_prepare
                           PRIVATE HDF5::HDF5)
target_compile_definitions(sphcast_app PRIVATE SPHCAST_VERSION="${PROJECT_VERSION}")
sphcast_dealii_target(sphcast_app)
target_precompile_headers(sphcast_app PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/app_pch.h)

add_executable(sphcast ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
target_link_libraries(sphcast PRIVATE sphcast_app)
sphcast_dealii_target(sphcast)
