# The scenes with known answers and the benchmark drivers that the tests,
# `sphcast verify` and `sphcast bench` share: not part of the production
# libraries, so a user's build of sph/ and fem/ carries no reference case.
#   sphcast_verification_sph: flow and heat reference scenes, SPH throughput
#                             (deal.II-free, like sph/)
#   sphcast_verification_fem: mould reference cases and FEM benchmarks
#                             (through the fem facade only)
add_library(sphcast_verification_sph STATIC
  ${CMAKE_CURRENT_SOURCE_DIR}/src/flow_reference_scenes.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/src/heat_reference_scenes.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sph_benchmark.cc)
target_include_directories(sphcast_verification_sph PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(sphcast_verification_sph PUBLIC sphcast_sph)
sphcast_sph_flags(sphcast_verification_sph)

if(TARGET sphcast_fem)
  add_library(sphcast_verification_fem STATIC
    ${CMAKE_CURRENT_SOURCE_DIR}/src/mould_reference_cases.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/src/mould_benchmark.cc)
  target_include_directories(sphcast_verification_fem PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
  target_link_libraries(sphcast_verification_fem PUBLIC sphcast_fem)
  sphcast_sph_flags(sphcast_verification_fem)
endif()
