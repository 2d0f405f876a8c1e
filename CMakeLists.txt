cmake_minimum_required(VERSION 3.20)
project(chuteflow VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# The target ISA: "native" (the build machine's CPU, the default), or any -march value, e.g.
# x86-64-v3 (AVX2 + FMA: most cluster nodes since 2015) or x86-64-v4 (AVX-512) for a binary
# that runs on every node of a cluster; a binary started on a CPU that lacks its ISA says so
# in one line and exits 4 (src/cli/cpu_check.cpp).
set(CHUTEFLOW_ARCH "native" CACHE STRING "Target ISA: native, or a -march value (x86-64-v3, ...)")
# Kept for old build folders: OFF means the compiler's default ISA.
option(CHUTEFLOW_NATIVE "Optimise for the target ISA CHUTEFLOW_ARCH (OFF: compiler default)" ON)
option(CHUTEFLOW_BUILD_TESTS "Build the test suite" ON)
option(CHUTEFLOW_BUILD_BENCH "Build the Google Benchmark micro-benchmarks" ON)
option(CHUTEFLOW_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CHUTEFLOW_FUZZ "Build the libFuzzer targets (clang; implies the sanitizers)" OFF)
option(CHUTEFLOW_MPI "Share sweep points among MPI ranks when OpenMPI is found" ON)

add_compile_options(-Wall -Wextra -Wpedantic)
if(CHUTEFLOW_NATIVE AND NOT CHUTEFLOW_ARCH STREQUAL "")
  add_compile_options(-march=${CHUTEFLOW_ARCH})
endif()
# Floating-point contraction is kept off so that a given binary and thread count give
# bitwise-identical runs whatever the optimiser decides to fuse.
add_compile_options(-ffp-contract=off)
if(CHUTEFLOW_SANITIZE OR CHUTEFLOW_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(CHUTEFLOW_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(GSL REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(PkgConfig REQUIRED)
if(CHUTEFLOW_MPI)
  find_package(MPI COMPONENTS CXX)
endif()
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)

add_subdirectory(src)

if(CHUTEFLOW_FUZZ)
  add_subdirectory(fuzz)
endif()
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
