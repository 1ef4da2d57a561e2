# reduced: the paper's reduced model (closed forms) and its 1D dynamics; core only,
# so a program of the reduced model links no FEM and no HDF5.
file(GLOB REDUCED_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(groove_reduced ${REDUCED_SOURCES})
add_library(groove::reduced ALIAS groove_reduced)
target_include_directories(groove_reduced PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(groove_reduced PUBLIC groove::core Eigen3::Eigen)
