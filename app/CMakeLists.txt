# app: the `groove` command line, a thin shell over the libraries.
file(GLOB APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(groove ${APP_SOURCES} ${GROOVE_VERSION_CPP})
add_dependencies(groove groove_version)
target_link_libraries(groove PRIVATE groove::optimize groove::calibrate groove::solver groove::geometry
                      CLI11::CLI11 tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
target_compile_definitions(groove PRIVATE GROOVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(MPI_CXX_FOUND)  # sweeps hand cases out over MPI when launched by mpirun
  target_link_libraries(groove PRIVATE MPI::MPI_CXX)
  target_compile_definitions(groove PRIVATE GROOVE_HAVE_MPI)
endif()
install(TARGETS groove RUNTIME DESTINATION bin)
