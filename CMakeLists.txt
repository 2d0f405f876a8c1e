cmake_minimum_required(VERSION 3.20)
project(chuteflow VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(CHUTEFLOW_NATIVE "Optimise for the build machine's CPU (-march=native)" ON)
option(CHUTEFLOW_BUILD_TESTS "Build the test suite" ON)
option(CHUTEFLOW_BUILD_BENCH "Build the Google Benchmark micro-benchmarks" ON)

add_compile_options(-Wall -Wextra -Wpedantic)
if(CHUTEFLOW_NATIVE)
  add_compile_options(-march=native)
endif()
# Floating-point contraction is kept off so that a given binary and thread count give
# bitwise-identical runs whatever the optimiser decides to fuse.
add_compile_options(-ffp-contract=off)

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(GSL REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)

add_subdirectory(src)

if(CHUTEFLOW_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CHUTEFLOW_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
