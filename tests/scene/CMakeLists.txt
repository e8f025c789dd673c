a3syn_add_test(a3syn_scene_tests
  SOURCES sdf_procedural_test.cpp sdf_shared_test.cpp sdf_lazy_test.cpp metrics_io_test.cpp
  LIBS a3syn_scene)
