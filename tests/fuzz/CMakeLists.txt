# libFuzzer targets (tools/fuzz.sh): built with clang and -fsanitize=fuzzer-no-link,address,
# undefined for the whole build (CMAKE_CXX_FLAGS), linked here with libFuzzer's main.
foreach(target fuzz_case_loader fuzz_mesh_reader fuzz_mesh_builder)
  add_executable(${target} ${target}.cpp)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_case_loader PRIVATE ember_config)
target_link_libraries(fuzz_mesh_reader PRIVATE ember_mesh)
target_link_libraries(fuzz_mesh_builder PRIVATE ember_mesh)
