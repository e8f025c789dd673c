# Placeholder until the module is written; replaced by its real library.
add_library(a3syn_render INTERFACE)
target_link_libraries(a3syn_render INTERFACE a3syn_asset)
