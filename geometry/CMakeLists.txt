# geometry: the gmsh generator of the block, meshes and their I/O.
file(GLOB GEOMETRY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(groove_geometry ${GEOMETRY_SOURCES})
add_library(groove::geometry ALIAS groove_geometry)
target_include_directories(groove_geometry PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(groove_geometry PUBLIC groove::core Eigen3::Eigen PRIVATE Gmsh::Gmsh OpenMP::OpenMP_CXX)
