groove_add_test(test_cli SOURCES test_cli.cpp LIBS groove::solver)
add_dependencies(test_cli groove)
groove_add_test(test_sweep SOURCES test_sweep.cpp LIBS groove::solver)
add_dependencies(test_sweep groove)
