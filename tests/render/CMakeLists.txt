a3syn_add_test(a3syn_render_tests
  SOURCES camera_test.cpp rasterizer_test.cpp shading_test.cpp layers_test.cpp views_test.cpp image_test.cpp
  LIBS a3syn_render)

# Acceptance on the shared scenes and rigs (skips without ../shared): needs the readers, the
# rig and the scene module's BVH for the ray-casting reference.
a3syn_add_test(a3syn_render_shared_tests
  SOURCES shared_test.cpp
  LIBS a3syn_render a3syn_scene a3syn_asset a3syn_rig)

# The render and bench raster commands run as a user would.
a3syn_add_test(a3syn_render_cli_tests
  SOURCES cli_render_test.cpp
  LIBS a3syn_render)
add_dependencies(a3syn_render_cli_tests a3syn)
