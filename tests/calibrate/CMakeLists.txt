groove_add_test(test_reduced_model SOURCES test_reduced_model.cpp LIBS groove::reduced)
groove_add_test(test_reduced_dynamics SOURCES test_reduced_dynamics.cpp LIBS groove::reduced groove::runfile)
groove_add_test(test_calibration SOURCES test_calibration.cpp LIBS groove::calibrate ${HDF5_C_LIBRARIES} ${HDF5_LIBRARIES})
target_include_directories(test_calibration SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
add_dependencies(test_calibration groove)  # its CLI cases run the groove binary
