groove_add_test(test_target SOURCES test_target.cpp LIBS groove::optimize)
