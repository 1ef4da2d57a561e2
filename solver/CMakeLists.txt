# solver: physics parameters, friction law, the FEM (elements, assembly, contact,
# integrators), stick-slip analysis, run files, the library run call and scheduler.
file(GLOB SOLVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(groove_solver ${SOLVER_SOURCES})
add_library(groove::solver ALIAS groove_solver)
target_include_directories(groove_solver PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(groove_solver SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_link_libraries(groove_solver PUBLIC groove::geometry Eigen3::Eigen OpenMP::OpenMP_CXX
                      PRIVATE ${HDF5_C_LIBRARIES} ${HDF5_LIBRARIES} CHOLMOD::CHOLMOD LAPACK::LAPACK)
target_compile_definitions(groove_solver PRIVATE ${HDF5_DEFINITIONS})
