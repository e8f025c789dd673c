# The method end to end: placement, the two stages, proposal sources and correspondences,
# outputs. Model backends implement model_backends.h and are handed in from the apps.
add_library(a3syn_pipeline
  cases.cpp
  placement.cpp
  posed_glb.cpp
  correspondence.cpp
  feature_correspondence.cpp
  view_render.cpp
  clip_choice.cpp
  clip_source.cpp
  oracle_source.cpp
  images_source.cpp
  inpainter_source.cpp
  records.cpp
  overlay.cpp
  pipeline.cpp
  pipeline_presets.cpp
  clip_score.cpp
  run_directory.cpp
  outputs.cpp
  report_viewer.cpp
  job.cpp
  result_check.cpp
)
target_link_libraries(a3syn_pipeline
  PUBLIC a3syn_optim a3syn_render a3syn_scene nlohmann_json::nlohmann_json
  PRIVATE a3syn_warnings)
