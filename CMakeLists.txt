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

option(GROOVE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GROOVE_BUILD_BENCHMARKS "Build the benchmarks" ON)

# Dependencies (DESIGN.md section 4); every one is a Debian package installed by
# scripts/install-deps.sh.
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Gmsh REQUIRED)                       # cmake/FindGmsh.cmake
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# NLopt's C++ library has its own config next to the C one (Debian: cmake/nlopt_cxx).
find_path(NLOPT_CXX_CONFIG_DIR NLoptConfig.cmake
          PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake /usr/lib/cmake /usr/local/lib/cmake
          PATH_SUFFIXES nlopt_cxx NO_DEFAULT_PATH)
find_package(NLopt CONFIG REQUIRED HINTS ${NLOPT_CXX_CONFIG_DIR})
if(NOT TARGET NLopt::nlopt_cxx)
  message(FATAL_ERROR "NLopt found without its C++ library (Debian: libnlopt-cxx-dev)")
endif()
set(BLA_VENDOR Generic)  # FindBLAS (run by Ceres' FindSuiteSparse) would take ATLAS
find_package(Ceres REQUIRED)
# Debian's Ceres was built against ATLAS and names libf77blas/libatlas in its link
# interface; linked first, they take every BLAS symbol, CHOLMOD's too (ATLAS's
# reference triangular solves made our forward/back solves about 2x slower). Keep the
# generic libblas.so.3 / liblapack.so.3, which Debian's alternatives point at OpenBLAS.
get_target_property(_ceres_libs Ceres::ceres INTERFACE_LINK_LIBRARIES)
list(FILTER _ceres_libs EXCLUDE REGEX "lib(f77blas|atlas)\\.so$")
set_target_properties(Ceres::ceres PROPERTIES INTERFACE_LINK_LIBRARIES "${_ceres_libs}")
find_package(CHOLMOD REQUIRED)                    # cmake/FindCHOLMOD.cmake
find_package(LAPACK REQUIRED)                     # the face Newton's dense LU (OpenBLAS)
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
