add_library(a3syn_rig
  pose.cpp
  axis_angle.cpp
  placement_json.cpp
  rotation_gradient.cpp
  forward_kinematics.cpp
  lbs.cpp
  degrees_of_freedom.cpp
  clip_sampling.cpp
  posed_asset.cpp
  rig_checks.cpp
  freeze_pose.cpp
  posed_mesh.cpp
)
target_link_libraries(a3syn_rig PUBLIC a3syn_asset PRIVATE a3syn_warnings)
