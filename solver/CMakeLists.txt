# solver: the FEM (elements, assembly, contact, the block model, relaxation,
# integrators), the library run call and the scheduler.
file(GLOB SOLVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(groove_solver ${SOLVER_SOURCES})
add_library(groove::solver ALIAS groove_solver)
target_include_directories(groove_solver PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(groove_solver PUBLIC groove::core groove::geometry groove::runfile Eigen3::Eigen
                      OpenMP::OpenMP_CXX PRIVATE CHOLMOD::CHOLMOD LAPACK::LAPACK)
