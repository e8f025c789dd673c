a3syn_add_test(a3syn_corr_tests
  SOURCES bone_correspondence_test.cpp bone_verification_test.cpp feature_matching_test.cpp
    classical_relight_test.cpp kinematic_matching_test.cpp
  LIBS a3syn_corr)
