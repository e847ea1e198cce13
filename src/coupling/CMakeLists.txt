# The coupling of particles and gas (Eqs. 20, 24-33): locating particles in cells, void fraction.
add_library(ember_coupling cell_locator.cpp coupled_solver.cpp exchange.cpp models.cpp tube_bins.cpp
  smoothing.cpp tube_statistics.cpp void_fraction.cpp)
target_link_libraries(ember_coupling PUBLIC ember_mesh ember_dem ember_cfd PRIVATE fmt::fmt)
