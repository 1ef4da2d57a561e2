# optimize: inverting the reduced model for a target mu_M, the NLopt search over
# groove width, depth and pillar count, and the closed loop with the FEM.
file(GLOB OPTIMIZE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(groove_optimize ${OPTIMIZE_SOURCES})
add_library(groove::optimize ALIAS groove_optimize)
target_include_directories(groove_optimize PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(groove_optimize PUBLIC groove::reduced
                      PRIVATE groove::nlopt)
