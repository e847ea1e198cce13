ember_test(test_mesh SOURCES test_mesh_builder.cpp test_gmsh_reader.cpp test_gmsh_report.cpp
           test_mesh_quality.cpp
           LIBS ember_mesh)
