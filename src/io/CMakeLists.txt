# Placeholder until the writers land.
add_library(ember_io INTERFACE)
target_link_libraries(ember_io INTERFACE ember_core ember_dem)
