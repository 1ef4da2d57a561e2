find_package(GTest REQUIRED)
include(GoogleTest)

# groove_add_test(NAME SOURCES... LIBS ...): one GoogleTest executable, its cases
# registered with ctest individually.
function(groove_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE GROOVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(TARGET groove)
    target_compile_definitions(${name} PRIVATE GROOVE_BINARY="$<TARGET_FILE:groove>")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

foreach(layer geometry solver calibrate optimize app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()
