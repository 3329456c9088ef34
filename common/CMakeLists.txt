# sphcast_common: deal.II-free utilities every layer uses (input errors,
# atomic files, JSON, progress). Kept tiny so that sph/ still builds in seconds.
find_package(nlohmann_json 3 QUIET)
if(NOT nlohmann_json_FOUND)
  message(FATAL_ERROR "sphcast needs nlohmann-json (Debian: apt-get install nlohmann-json3-dev).")
endif()
file(GLOB SPHCAST_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
add_library(sphcast_common STATIC ${SPHCAST_COMMON_SOURCES})
target_include_directories(sphcast_common PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(sphcast_common PUBLIC nlohmann_json::nlohmann_json)
target_compile_options(sphcast_common PRIVATE -Wall -Wextra $<$<CONFIG:Release>:-O2>)
