# The benchmark harness: synthetic targets from renders, recovery runs, step timing, the
# cases bench (the pipeline on benchmark cases, scored against their targets).
add_library(a3syn_bench_harness
  synthetic_targets.cpp
  recovery.cpp
  step_benchmark.cpp
  pose_error.cpp
  match_corruption.cpp
  corrupted_services.cpp
  match_audit.cpp
  contact_sheet.cpp
  case_bench.cpp
  seed_runs.cpp
)
target_link_libraries(a3syn_bench_harness
  PUBLIC a3syn_optim a3syn_render a3syn_pipeline a3syn_asset a3syn_scene
  PRIVATE a3syn_warnings)
