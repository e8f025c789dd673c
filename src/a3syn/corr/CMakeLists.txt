add_library(a3syn_corr
  bone_correspondence.cpp
  bone_verification.cpp
  feature_map.cpp
  classical_features.cpp
  feature_matching.cpp
  kinematic_matching.cpp
)
target_link_libraries(a3syn_corr PUBLIC a3syn_core PRIVATE a3syn_render a3syn_warnings)
