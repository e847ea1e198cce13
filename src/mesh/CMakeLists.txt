# Placeholder until the Gmsh reader lands.
add_library(ember_mesh INTERFACE)
target_link_libraries(ember_mesh INTERFACE ember_core)
