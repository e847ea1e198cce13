add_library(ember_dem
  particle_store.cpp
  walls.cpp
  walls_from_mesh.cpp
  dem_solver.cpp
  insertion.cpp
  contact/contact_model.cpp)
# dem sees the mesh's boundary faces only (walls_from_mesh); it never includes cfd.
target_link_libraries(ember_dem PUBLIC ember_core ember_mesh OpenMP::OpenMP_CXX PRIVATE fmt::fmt)
