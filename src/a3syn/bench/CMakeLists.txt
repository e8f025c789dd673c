# The benchmark harness: synthetic targets from renders, recovery runs, step timing.
add_library(a3syn_bench_harness
  synthetic_targets.cpp
  recovery.cpp
  step_benchmark.cpp
)
target_link_libraries(a3syn_bench_harness
  PUBLIC a3syn_optim a3syn_render
  PRIVATE a3syn_warnings)
