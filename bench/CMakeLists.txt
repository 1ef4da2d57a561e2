# Benchmarks: standalone programs that print measured numbers (never run by ctest).
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE groove::optimize groove::calibrate groove::reduced groove::solver groove::geometry
                        CHOLMOD::CHOLMOD)
endforeach()
