# sbik for CMake projects (Zephyr, ESP-IDF, the Pico SDK, plain
# add_subdirectory users): the library compiled from its sources with the
# consumer's limits and scalar type, which travel with the target as PUBLIC
# definitions, so the consumer's code and the archive always agree.
#
#   set(SBIK_USE_FLOAT ON)          # optional: float instead of double
#   set(SBIK_MAX_JOINTS 7)          # optional: any limit of sbik_config.h
#   add_subdirectory(path/to/sbik sbik)
#   target_link_libraries(app PRIVATE sbik::sbik)        # solver, linear algebra, runner
#   target_link_libraries(app PRIVATE sbik::port_posix)  # the POSIX port (Linux, BSD)
#
# On a microcontroller, link your own port (see port/template/) instead of
# sbik::port_posix. The Makefile stays the reference build; this file
# compiles the same sources.
cmake_minimum_required(VERSION 3.13)
project(sbik VERSION 0.4.0 LANGUAGES C)

option(SBIK_USE_FLOAT "float scalar instead of double" OFF)
set(SBIK_LIMITS MAX_JOINTS MAX_TASKS MAX_TASK_ROWS MAX_ENUMERATED MAX_STACK_ROWS SVD_MAX_SWEEPS)
foreach(limit IN LISTS SBIK_LIMITS)
  set(SBIK_${limit} "" CACHE STRING "sbik_config.h's SBIK_${limit} (empty: its default)")
endforeach()

set(SBIK_DEFINITIONS)
if(SBIK_USE_FLOAT)
  list(APPEND SBIK_DEFINITIONS SBIK_USE_FLOAT)
endif()
foreach(limit IN LISTS SBIK_LIMITS)
  if(NOT "${SBIK_${limit}}" STREQUAL "")
    list(APPEND SBIK_DEFINITIONS "SBIK_${limit}=${SBIK_${limit}}")
  endif()
endforeach()

set(SBIK_SOURCES
  src/abi.c src/controller.c src/enumerate.c src/linalg.c src/rate.c
  src/safety.c src/solver.c src/status.c src/svd.c)
# Sources added since this list was written still belong to the library.
file(GLOB SBIK_ALL_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.c")
list(TRANSFORM SBIK_SOURCES PREPEND "${CMAKE_CURRENT_SOURCE_DIR}/")
list(APPEND SBIK_SOURCES ${SBIK_ALL_SOURCES})
list(REMOVE_DUPLICATES SBIK_SOURCES)

add_library(sbik STATIC ${SBIK_SOURCES})
add_library(sbik::sbik ALIAS sbik)
target_include_directories(sbik
  PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include"
  PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_compile_definitions(sbik PUBLIC ${SBIK_DEFINITIONS})
target_compile_features(sbik PUBLIC c_std_99)
set_target_properties(sbik PROPERTIES C_EXTENSIONS OFF)
include(CheckLibraryExists)
check_library_exists(m sqrt "" SBIK_HAVE_LIBM)
if(SBIK_HAVE_LIBM)
  target_link_libraries(sbik PUBLIC m)
endif()

# The port contract header, for the application's own port.
add_library(sbik_port INTERFACE)
add_library(sbik::port ALIAS sbik_port)
target_include_directories(sbik_port INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}/port")

if(UNIX)
  find_package(Threads)
  add_library(sbik_port_posix STATIC "${CMAKE_CURRENT_SOURCE_DIR}/port/posix/sbik_port_posix.c")
  add_library(sbik::port_posix ALIAS sbik_port_posix)
  target_include_directories(sbik_port_posix PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/port/posix")
  target_link_libraries(sbik_port_posix PUBLIC sbik_port)
  if(Threads_FOUND)
    target_link_libraries(sbik_port_posix PUBLIC Threads::Threads)
  endif()
endif()
