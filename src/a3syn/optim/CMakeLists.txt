add_library(a3syn_optim
  parameters.cpp
  articulation.cpp
  losses.cpp
  objective.cpp
  adam.cpp
  fit.cpp
  fit_check.cpp
  view_filter.cpp
  bone_trim.cpp
  presets.cpp
  targets_io.cpp
  convergence_plot.cpp
  fit_pose.cpp
)
target_link_libraries(a3syn_optim
  PUBLIC a3syn_rig a3syn_scene a3syn_corr
  PRIVATE a3syn_warnings)
