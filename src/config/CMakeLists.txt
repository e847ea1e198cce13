# Placeholder until the schema and loader land.
add_library(ember_config INTERFACE)
target_link_libraries(ember_config INTERFACE ember_core)
