ember_test(test_io
  SOURCES test_vtk_particles.cpp test_pvd_series.cpp test_segments_csv.cpp test_restart.cpp
          test_atomic_write.cpp test_plot_bed.cpp test_checkpoint.cpp test_vtk_mesh.cpp
  LIBS ember_io)
