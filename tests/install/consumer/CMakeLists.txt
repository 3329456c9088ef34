# A project outside sphcast that uses the installed package: configured,
# built and run by the ctest test Install.FindPackageConsumer.
cmake_minimum_required(VERSION 3.16)
project(sphcast_consumer LANGUAGES CXX C)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(sphcast 0.1 REQUIRED)
add_executable(sphcast_consumer main.cc)
target_link_libraries(sphcast_consumer PRIVATE sphcast::sph sphcast::fem)
