add_library(ember_dem
  particle_store.cpp
  walls.cpp
  dem_solver.cpp
  insertion.cpp
  contact/contact_model.cpp)
target_link_libraries(ember_dem PUBLIC ember_core OpenMP::OpenMP_CXX PRIVATE fmt::fmt)
