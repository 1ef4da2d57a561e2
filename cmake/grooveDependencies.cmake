# The dependencies of groove's libraries, found the same way by groove's own build
# (CMakeLists.txt) and by a project's find_package(groove) (grooveConfig.cmake): the
# exported targets name these imported targets. Every one is a Debian package installed
# by scripts/install-deps.sh; elsewhere CMAKE_PREFIX_PATH or <Package>_ROOT finds them.
# Gmsh and CHOLMOD ship no CMake config: FindGmsh.cmake and FindCHOLMOD.cmake, beside
# this file, must be on CMAKE_MODULE_PATH.
include(CMakeFindDependencyMacro)
# find_package(... REQUIRED) in the build; in the config find_dependency(), which makes
# find_package(groove) fail as a whole (quietly, when asked to be quiet) instead.
macro(groove_dependency)
  if(GROOVE_FIND_AS_DEPENDENCY)
    find_dependency(${ARGN})
  else()
    find_package(${ARGN} REQUIRED)
  endif()
endmacro()

groove_dependency(OpenMP COMPONENTS CXX)
groove_dependency(Eigen3 3.3 NO_MODULE)
groove_dependency(Gmsh)
groove_dependency(CHOLMOD)
set(BLA_VENDOR Generic)  # FindBLAS (here and in Ceres' FindSuiteSparse) would take ATLAS
groove_dependency(LAPACK)                         # the face Newton's dense LU (OpenBLAS)
# The solver links HDF5 by the paths FindHDF5 gives, which the exported targets keep.
if(NOT GROOVE_FIND_AS_DEPENDENCY)
  find_package(HDF5 REQUIRED COMPONENTS C)
endif()

# NLopt: the design search needs nlopt.hpp (header-only over the C API) and COBYLA, which
# every build of NLopt has. Debian ships two configs in one prefix, cmake/nlopt
# (NLopt::nlopt) and cmake/nlopt_cxx (NLopt::nlopt_cxx, with the C++ algorithms); both
# match find_package's search, in directory order. Sorting the matches by name,
# descending, takes nlopt_cxx where a prefix has both; an upstream install has one
# config whose NLopt::nlopt carries the C++ API. groove::nlopt is whichever was found.
set(_groove_sort_order "${CMAKE_FIND_PACKAGE_SORT_ORDER}")
set(_groove_sort_direction "${CMAKE_FIND_PACKAGE_SORT_DIRECTION}")
set(CMAKE_FIND_PACKAGE_SORT_ORDER NAME)
set(CMAKE_FIND_PACKAGE_SORT_DIRECTION DEC)
find_package(NLopt CONFIG QUIET)  # caches NLopt_DIR, the config it took
set(CMAKE_FIND_PACKAGE_SORT_ORDER "${_groove_sort_order}")
set(CMAKE_FIND_PACKAGE_SORT_DIRECTION "${_groove_sort_direction}")
groove_dependency(NLopt CONFIG)   # that config again, or the report that there is none
if(NOT TARGET groove::nlopt)
  add_library(groove::nlopt INTERFACE IMPORTED)
  if(TARGET NLopt::nlopt_cxx)
    target_link_libraries(groove::nlopt INTERFACE NLopt::nlopt_cxx)
  else()
    target_link_libraries(groove::nlopt INTERFACE NLopt::nlopt)
  endif()
endif()

groove_dependency(Ceres)
# Debian's Ceres was built against ATLAS and names libf77blas/libatlas in its link
# interface; linked first, they take every BLAS symbol, CHOLMOD's too (ATLAS's
# reference triangular solves made our forward/back solves about 2x slower). Keep the
# generic libblas.so.3 / liblapack.so.3, which Debian's alternatives point at OpenBLAS.
get_target_property(_ceres_libs Ceres::ceres INTERFACE_LINK_LIBRARIES)
list(FILTER _ceres_libs EXCLUDE REGEX "lib(f77blas|atlas)\\.so$")
set_target_properties(Ceres::ceres PROPERTIES INTERFACE_LINK_LIBRARIES "${_ceres_libs}")
