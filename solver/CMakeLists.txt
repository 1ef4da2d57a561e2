# solver: the FEM (elements, assembly, contact, the block model, relaxation,
# integrators), the library run call and the scheduler.
file(GLOB SOLVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(groove_solver ${SOLVER_SOURCES})
add_library(groove::solver ALIAS groove_solver)
target_include_directories(groove_solver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(groove_solver PUBLIC groove::core groove::geometry groove::runfile Eigen3::Eigen
                      OpenMP::OpenMP_CXX PRIVATE CHOLMOD::CHOLMOD LAPACK::LAPACK)
