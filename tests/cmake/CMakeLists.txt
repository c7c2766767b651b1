# A tiny firmware-style consumer of sbik's CMake entry point (make
# check-cmake configures and builds it twice: the defaults, and float with
# 7 joints). The consumer's code sees the limits the library was compiled
# with because they come with the target.
cmake_minimum_required(VERSION 3.13)
project(sbik_cmake_consumer LANGUAGES C)
add_subdirectory("${CMAKE_CURRENT_SOURCE_DIR}/../.." sbik)
add_executable(consumer "${CMAKE_CURRENT_SOURCE_DIR}/../install/consumer.c")
target_compile_definitions(consumer PRIVATE SBIK_CONSUMER_PORT_IN_REPO)
target_link_libraries(consumer PRIVATE sbik::sbik sbik::port_posix)
