# app: the `groove` command line, a thin shell over the libraries. Everything but
# main() is the groove_cli library, which the tests also call in-process.
file(GLOB APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(groove_cli STATIC ${APP_SOURCES} ${GROOVE_VERSION_CPP})
add_dependencies(groove_cli groove_version)
target_include_directories(groove_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(groove_cli PUBLIC groove::optimize groove::calibrate groove::reduced groove::solver
                      groove::runfile groove::geometry groove::core
                      CLI11::CLI11 tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
# An installed groove finds the plot scripts relative to its binary (cmake/grooveInstall.cmake).
file(RELATIVE_PATH plot_dir /prefix/${CMAKE_INSTALL_BINDIR} /prefix/${CMAKE_INSTALL_DATADIR}/groove)
target_compile_definitions(groove_cli PRIVATE GROOVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           GROOVE_PLOT_DIR_FROM_BIN="${plot_dir}")
if(MPI_CXX_FOUND)  # sweeps hand cases out over MPI when launched by mpirun
  target_link_libraries(groove_cli PUBLIC MPI::MPI_CXX)
  target_compile_definitions(groove_cli PRIVATE GROOVE_HAVE_MPI)
endif()
add_executable(groove main.cpp)
target_link_libraries(groove PRIVATE groove_cli)
install(TARGETS groove RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
