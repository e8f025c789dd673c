# The procedural quadruped and scenes that the demo and the tests build in code.
add_library(a3syn_examples
  example_quadruped.cpp
  example_quadruped_clips.cpp
  example_scene.cpp
)
target_link_libraries(a3syn_examples PUBLIC a3syn_rig PRIVATE a3syn_warnings)
