a3syn_add_test(a3syn_render_tests
  SOURCES camera_test.cpp rasterizer_test.cpp shading_test.cpp layers_test.cpp views_test.cpp image_test.cpp
  LIBS a3syn_render)
