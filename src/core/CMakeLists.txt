add_library(ember_core atomic_file.cpp)
target_include_directories(ember_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(ember_core PUBLIC fmt::fmt)
