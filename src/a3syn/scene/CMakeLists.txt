add_library(a3syn_scene
  triangle_geometry.cpp
  bvh.cpp
  boundary_edges.cpp
  scene_mesh.cpp
  scene_sdf.cpp
  sdf_field.cpp
  scene_sdf_field.cpp
  sdf_io.cpp
  metrics.cpp
  slice_png.cpp
)
target_link_libraries(a3syn_scene
  PUBLIC a3syn_rig
  PRIVATE a3syn_warnings)
