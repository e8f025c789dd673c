a3syn_add_test(a3syn_render_tests
  SOURCES camera_test.cpp rasterizer_test.cpp
  LIBS a3syn_render)
