# Geometry layer: validation, the gmsh generator, physical groups, .msh I/O.
groove_add_test(geometry_tests
  SOURCES test_validation.cpp test_generator.cpp test_groups.cpp test_msh_io.cpp test_block_mesh.cpp
  LIBS groove::geometry Gmsh::Gmsh OpenMP::OpenMP_CXX)
