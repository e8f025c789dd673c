add_library(a3syn_corr
  bone_correspondence.cpp
)
target_link_libraries(a3syn_corr PUBLIC a3syn_core PRIVATE a3syn_warnings)
