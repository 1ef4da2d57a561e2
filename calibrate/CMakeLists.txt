# calibrate: the Ceres fit of the reduced model's alpha to FEM runs (run files or
# a table); no FEM.
file(GLOB CALIBRATE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(groove_calibrate ${CALIBRATE_SOURCES})
add_library(groove::calibrate ALIAS groove_calibrate)
target_include_directories(groove_calibrate PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(groove_calibrate PUBLIC groove::reduced groove::runfile Eigen3::Eigen
                      PRIVATE Ceres::ceres)
