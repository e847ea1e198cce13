# Case files: the declared schema (case_schema.cpp), its loader and its documentation.
add_library(ember_config load_case.cpp case_schema.cpp schema.cpp)
target_link_libraries(ember_config PUBLIC ember_core PRIVATE yaml-cpp)
