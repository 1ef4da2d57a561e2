# Numbered examples (examples/README.md): short programs on groove::groove, the target an
# installed package exports. Each test runs one and checks its output against the
# command line for the same inputs (check.py).
foreach(ex ex1_flat_block ex2_design ex3_user_mesh)
  add_executable(${ex} ${ex}.cpp)
  target_link_libraries(${ex} PRIVATE groove::groove)
endforeach()

if(GROOVE_BUILD_TESTS AND EXISTS /usr/bin/python3)
  foreach(ex ex1_flat_block ex2_design ex3_user_mesh)
    add_test(NAME example_${ex}
             COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check.py ${ex} $<TARGET_FILE:${ex}>
                     $<TARGET_FILE:groove> ${CMAKE_CURRENT_BINARY_DIR}/${ex}_check)
    set_tests_properties(example_${ex} PROPERTIES TIMEOUT 300 ENVIRONMENT "OMP_WAIT_POLICY=passive")
  endforeach()
endif()
