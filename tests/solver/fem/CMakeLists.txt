# FEM core layer: element kernels, assembly, matrix-free internal force, verification.
groove_add_test(test_solver_fem SOURCES test_tet4.cpp test_assembly.cpp test_verification.cpp
                LIBS groove::solver)
