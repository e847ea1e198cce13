add_library(ember_dem particle_store.cpp)
target_link_libraries(ember_dem PUBLIC ember_core ember_mesh OpenMP::OpenMP_CXX)
