add_library(a3syn_render
  camera.cpp
)
target_link_libraries(a3syn_render PUBLIC a3syn_asset_model PRIVATE a3syn_warnings)
