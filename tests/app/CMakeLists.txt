ember_test(test_app SOURCES case_check_tests.cpp settled_bed_tests.cpp run_control_tests.cpp
  quick_case_tests.cpp snapshot_schedule_tests.cpp
  LIBS ember_app)
target_compile_definitions(test_app PRIVATE EMBER_EXECUTABLE="$<TARGET_FILE:ember>")
add_dependencies(test_app ember)
# checkpoint_watch.hpp: the inotify watch on checkpoint temporaries, shared with the io tests.
target_include_directories(test_app PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/io)
