groove_add_test(test_target SOURCES test_target.cpp LIBS groove::optimize)
groove_add_test(test_design_search SOURCES test_design_search.cpp LIBS groove::optimize)
