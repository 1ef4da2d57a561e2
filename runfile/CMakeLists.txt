# runfile: the HDF5 run file (with its XDMF companion), tables and checkpoints.
file(GLOB RUNFILE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(groove_runfile ${RUNFILE_SOURCES})
add_library(groove::runfile ALIAS groove_runfile)
target_include_directories(groove_runfile PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(groove_runfile SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_link_libraries(groove_runfile PUBLIC groove::core PRIVATE ${HDF5_C_LIBRARIES} ${HDF5_LIBRARIES})
target_compile_definitions(groove_runfile PRIVATE ${HDF5_DEFINITIONS})
