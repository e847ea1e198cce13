# Output and restart files: VTK particles, .pvd series, CSV walls, HDF5 restart files.
# HDF5 is private: only hdf5_file.cpp sees its headers.
add_library(ember_io checkpoint.cpp contact_history.cpp csv_series.cpp hdf5_file.cpp pvd_series.cpp restart.cpp segments_csv.cpp vtk_mesh.cpp
                     vtk_particles.cpp)
target_link_libraries(ember_io PUBLIC ember_core ember_dem PRIVATE HDF5::HDF5)
