add_library(ember_dem
  particle_store.cpp
  walls.cpp
  walls_from_mesh.cpp
  dem_solver.cpp
  insertion.cpp
  contact/contact_model.cpp)
# dem sees the mesh's boundary faces only (walls_from_mesh); it never includes cfd.
target_link_libraries(ember_dem PUBLIC ember_core ember_mesh OpenMP::OpenMP_CXX PRIVATE fmt::fmt)
# The pair loop's contact law runs over batches of contacts as vector code; gcc if-converts its
# Coulomb and rolling limits (a division, a square root) only when it may assume that floating
# point does not trap (ember never unmasks floating-point traps), and the vector widths it is
# compiled for give the same bits only without fused multiply-add.
set_source_files_properties(dem_solver.cpp PROPERTIES COMPILE_OPTIONS
                            "-fno-trapping-math;-ffp-contract=off")
