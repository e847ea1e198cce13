# The face-addressed mesh and its Gmsh reader. Gmsh stays PRIVATE: no header of ember_mesh
# includes gmsh.h, so the modules above never see it.
add_library(ember_mesh mesh.cpp mesh_builder.cpp mesh_quality.cpp gmsh_report.cpp gmsh_reader.cpp)
target_link_libraries(ember_mesh PUBLIC ember_core PRIVATE ${GMSH_LIBRARY})
target_include_directories(ember_mesh PRIVATE ${GMSH_INCLUDE_DIR})
