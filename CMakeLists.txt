cmake_minimum_required(VERSION 3.25)
project(peribeam VERSION 0.1.0 LANGUAGES C CXX)

# Release by default: the numerics are unusably slow in Debug.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(PERIBEAM_BUILD_TESTS "Build the GoogleTest suites" ON)
option(PERIBEAM_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(PERIBEAM_FUZZ "Build the libFuzzer scene-parser target (clang only; tools/scripts/fuzz.sh)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
  set(CMAKE_C_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

add_compile_options(-Wall -Wextra -Wpedantic -Wno-unused-parameter)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(peribeam_module)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(SuiteSparseDebian REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(core)
add_subdirectory(geometry)
add_subdirectory(render)
add_subdirectory(plugins)
add_subdirectory(tools)

if(PERIBEAM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(PERIBEAM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(PERIBEAM_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
