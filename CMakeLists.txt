cmake_minimum_required(VERSION 3.20)
project(ember VERSION 0.1.0 LANGUAGES C CXX)

# Release by default: users run long cases and benchmarks from the default build.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_LINK_DEPENDS_NO_SHARED ON)

option(EMBER_BUILD_TESTS "Build the GoogleTest suite" ON)
option(EMBER_BUILD_BENCH "Build the Google Benchmark micro-benchmarks" ON)
option(EMBER_NATIVE "Tune for the build machine (-march=native)" OFF)
option(EMBER_BUILD_FUZZ "Build the libFuzzer targets in tests/fuzz (clang; tools/fuzz.sh)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
# sqrt must be an instruction, not a libm call that sets errno, for the contact kernels to vectorise.
add_compile_options(-fno-math-errno)
if(EMBER_NATIVE)
  add_compile_options(-march=native)
endif()

find_package(OpenMP REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_library(GMSH_LIBRARY NAMES gmsh REQUIRED)
find_path(GMSH_INCLUDE_DIR gmsh.h REQUIRED)

# Library order (one way only; checked by tools/check_layering.sh):
#   core <- config ; core <- mesh ; mesh <- cfd ; mesh <- dem ; (cfd, dem) <- coupling ;
#   (mesh, dem) <- io ; everything <- app
add_subdirectory(src/core)
add_subdirectory(src/config)
add_subdirectory(src/mesh)
add_subdirectory(src/cfd)
add_subdirectory(src/dem)
add_subdirectory(src/coupling)
add_subdirectory(src/io)
add_subdirectory(src/app)

if(EMBER_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(EMBER_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(EMBER_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
