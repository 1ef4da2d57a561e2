cmake_minimum_required(VERSION 3.20)
project(groove VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Designing grooves on friction surfaces for a target static friction")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)  # install layout (bin, lib, include, share), used by every layer

option(GROOVE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GROOVE_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(GROOVE_BUILD_EXAMPLES "Build the examples (examples/README.md)" ON)

# Dependencies (DESIGN.md section 4); every one is a Debian package installed by
# scripts/install-deps.sh. The libraries' own are in cmake/grooveDependencies.cmake,
# which the installed package's grooveConfig.cmake runs too; the rest are the CLI's.
include(grooveDependencies)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(MPI COMPONENTS CXX)                  # sweeps; optional at build time

add_compile_options(-Wall -Wextra -Wpedantic)

# Version string baked into every run file and `groove --version`: regenerated at
# every build (cmake/version.cmake), since the run cache keys on it.
set(GROOVE_VERSION_CPP ${CMAKE_CURRENT_BINARY_DIR}/groove_version.cpp)
add_custom_target(groove_version ALL
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_CURRENT_SOURCE_DIR} -DOUT=${GROOVE_VERSION_CPP}
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${GROOVE_VERSION_CPP}
  COMMENT "groove version")

# The pipeline is the layout: core -> geometry -> runfile -> solver (the FEM);
# core -> reduced -> calibrate (with runfile) and optimize; app on top.
option(GROOVE_GEOMETRY_ONLY "Build only the geometry layer (for working on it alone)" OFF)
add_subdirectory(core)
add_subdirectory(geometry)
if(NOT GROOVE_GEOMETRY_ONLY)
  add_subdirectory(runfile)
  add_subdirectory(solver)
  add_subdirectory(reduced)
  add_subdirectory(calibrate)
  add_subdirectory(optimize)
  add_subdirectory(app)
  include(grooveInstall)  # the installable package: groove::groove, its config, groove.pc
endif()

if(GROOVE_BUILD_BENCHMARKS AND NOT GROOVE_GEOMETRY_ONLY)
  add_subdirectory(bench)
endif()

# The config-parser fuzz target (fuzz/): built with clang's libFuzzer as an
# external project, so the main build may use any compiler; ctest runs it for a
# bounded time (tests/CMakeLists.txt).
find_program(GROOVE_CLANGXX NAMES clang++ clang++-14 clang++-15 clang++-16)
option(GROOVE_FUZZ "Build the libFuzzer target for the config reader (needs clang++)" ON)
if(GROOVE_FUZZ AND GROOVE_CLANGXX AND NOT GROOVE_GEOMETRY_ONLY)
  include(ExternalProject)
  ExternalProject_Add(groove_fuzz
    SOURCE_DIR ${PROJECT_SOURCE_DIR}/fuzz
    BINARY_DIR ${PROJECT_BINARY_DIR}/fuzz
    CMAKE_ARGS -DCMAKE_CXX_COMPILER=${GROOVE_CLANGXX} -DCMAKE_BUILD_TYPE=RelWithDebInfo
               -DGROOVE_ROOT=${PROJECT_SOURCE_DIR}
    INSTALL_COMMAND ""
    BUILD_ALWAYS ON
    BUILD_BYPRODUCTS ${PROJECT_BINARY_DIR}/fuzz/fuzz_config)
  set(GROOVE_FUZZ_BINARY ${PROJECT_BINARY_DIR}/fuzz/fuzz_config)
endif()

if(GROOVE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(GROOVE_BUILD_EXAMPLES AND NOT GROOVE_GEOMETRY_ONLY)
  add_subdirectory(examples)
endif()
