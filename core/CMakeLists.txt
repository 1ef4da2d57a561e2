# core: what every layer shares and that needs no mesh, FEM or file format:
# parameters and their validation, the design, physics, the friction law, the
# stick-slip analysis, time control and the state archive. Eigen only.
file(GLOB CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(groove_core ${CORE_SOURCES})
add_library(groove::core ALIAS groove_core)
target_include_directories(groove_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(groove_core PUBLIC Eigen3::Eigen)
