ember_test(test_io
  SOURCES test_vtk_particles.cpp test_pvd_series.cpp test_segments_csv.cpp test_restart.cpp
          test_atomic_write.cpp test_plot_bed.cpp test_checkpoint.cpp test_vtk_mesh.cpp
  LIBS ember_io)
# The SIGKILL-while-writing and refused-write tests fork children that write checkpoints.
ember_test(test_io_failures
  SOURCES test_checkpoint_kill.cpp test_write_failures.cpp
  LIBS ember_io)
# Its own executable: it replaces fsync() and rename() to record their order.
ember_test(test_atomic_write_order SOURCES test_atomic_write_order.cpp LIBS ember_io)
