a3syn_add_test(a3syn_rig_tests
  SOURCES lbs_test.cpp clip_sampling_test.cpp reference_test.cpp axis_angle_test.cpp
  LIBS a3syn_asset a3syn_rig)
