add_library(a3syn_render
  color.cpp
  rasterizer.cpp
  shading.cpp
  relight.cpp
  layers.cpp
  camera_ring.cpp
  view_selection.cpp
  mask.cpp
  grid.cpp
  ring_sheet.cpp
  ring_choice.cpp
)
target_link_libraries(a3syn_render PUBLIC a3syn_asset PRIVATE a3syn_warnings)
