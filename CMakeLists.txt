cmake_minimum_required(VERSION 3.25)
project(kinescape VERSION 0.1.0 DESCRIPTION "Kinetic (DSMC) thermal atmospheric escape" LANGUAGES CXX)

if(PROJECT_SOURCE_DIR STREQUAL PROJECT_BINARY_DIR)
  message(FATAL_ERROR "kinescape: in-source builds are refused; use `make` or `cmake -B build`.")
endif()
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(KINESCAPE_BUILD_TESTS "Build the doctest suites" ON)
option(KINESCAPE_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
set(KINESCAPE_MPI AUTO CACHE STRING "MPI for kinescape sweep: AUTO (when found), ON or OFF")
set_property(CACHE KINESCAPE_MPI PROPERTY STRINGS AUTO ON OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

find_package(Boost 1.74 CONFIG REQUIRED COMPONENTS program_options)
find_package(Eigen3 3.3 CONFIG REQUIRED)
find_package(nlohmann_json 3.10 CONFIG REQUIRED)
find_package(Threads REQUIRED)

add_library(kinescape_warnings INTERFACE)
target_compile_options(kinescape_warnings INTERFACE -Wall -Wextra -Wpedantic
  $<$<BOOL:${KINESCAPE_WARNINGS_AS_ERRORS}>:-Werror>)

include(cmake/version.cmake)
add_subdirectory(lib)
add_subdirectory(apps)
if(KINESCAPE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(bench)
