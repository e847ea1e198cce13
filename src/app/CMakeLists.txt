add_library(ember_app case_setup.cpp gas_run.cpp mesh_report.cpp run_case.cpp run_control.cpp bench_dem.cpp
                      bench_cfd.cpp)
target_link_libraries(ember_app PUBLIC ember_config ember_mesh ember_dem ember_io ember_cfd ember_coupling
                      PRIVATE spdlog::spdlog fmt::fmt)

add_executable(ember main.cpp)
target_link_libraries(ember PRIVATE ember_app CLI11::CLI11)
# The executable sits at the top of the build folder: build/ember.
set_target_properties(ember PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
