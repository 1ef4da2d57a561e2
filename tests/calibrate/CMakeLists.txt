groove_add_test(test_reduced_model SOURCES test_reduced_model.cpp LIBS groove::calibrate)
groove_add_test(test_reduced_dynamics SOURCES test_reduced_dynamics.cpp LIBS groove::calibrate)
