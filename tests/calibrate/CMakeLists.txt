groove_add_test(test_reduced_model SOURCES test_reduced_model.cpp LIBS groove::calibrate)
groove_add_test(test_reduced_dynamics SOURCES test_reduced_dynamics.cpp LIBS groove::calibrate)
groove_add_test(test_calibration SOURCES test_calibration.cpp LIBS groove::calibrate)
add_dependencies(test_calibration groove)  # its CLI cases run the groove binary
