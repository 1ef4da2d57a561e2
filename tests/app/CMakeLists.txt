groove_add_test(test_cli SOURCES test_cli.cpp LIBS groove::solver)
add_dependencies(test_cli groove)
