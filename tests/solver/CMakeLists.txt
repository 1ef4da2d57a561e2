groove_add_test(test_solver_basics SOURCES test_friction_law.cpp test_time_control.cpp
                test_stick_slip.cpp test_run_file.cpp test_contact.cpp test_schur_factor.cpp
                test_run_scheduler.cpp test_gmres.cpp test_friction_agreement.cpp
                test_hodlr_face.cpp test_factor_cache.cpp test_tiled_blas.cpp
                LIBS groove::solver)
groove_add_test(test_rate_state_law SOURCES test_rate_state_law.cpp LIBS groove::solver)
groove_add_test(test_block SOURCES test_block.cpp LIBS groove::solver)
groove_add_test(test_creep_order SOURCES test_creep_order.cpp LIBS groove::solver)
# FEM-layer tests live in their own folder.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fem/CMakeLists.txt)
  add_subdirectory(fem)
endif()
groove_add_test(test_relaxation_variants SOURCES test_relaxation_variants.cpp LIBS groove::solver)
