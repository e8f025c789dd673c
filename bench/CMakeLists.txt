# Google Benchmark micro-benchmarks, added per module
set(A3SYN_BENCH_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "shared data for benchmarks")

# Skinning and loading of the shared rigs (issue 2's targets: LBS of ShibaInu <= 40 us,
# load + first skin of a ~1 MB GLB <= 20 ms).
add_executable(a3syn_bench_skinning skinning_bench.cpp)
target_link_libraries(a3syn_bench_skinning PRIVATE a3syn_asset a3syn_rig benchmark::benchmark a3syn_warnings)
target_compile_definitions(a3syn_bench_skinning PRIVATE A3SYN_SHARED_DIR="${A3SYN_BENCH_SHARED_DIR}")

# Rasterizer (issue 4's target: 100 ring views at 512x512 of living_room.glb with ShibaInu
# placed in it, ids and depth, <= 0.75 s on both cores; Open3D's Embree ray casting 2.26 s).
add_executable(a3syn_bench_raster raster_bench.cpp)
target_link_libraries(a3syn_bench_raster PRIVATE a3syn_render a3syn_scene a3syn_asset a3syn_rig
  a3syn_examples benchmark::benchmark a3syn_warnings)
target_compile_definitions(a3syn_bench_raster PRIVATE A3SYN_SHARED_DIR="${A3SYN_BENCH_SHARED_DIR}")

# Fitting (issue 5's target: one step <= 0.14 ms on ShibaInu; PyTorch 14.0 ms, Horse 20.3 ms).
add_executable(a3syn_bench_fit bench_fit.cpp)
target_link_libraries(a3syn_bench_fit PRIVATE a3syn_optim a3syn_asset a3syn_examples a3syn_bench_harness benchmark::benchmark a3syn_warnings)
target_compile_definitions(a3syn_bench_fit PRIVATE A3SYN_SHARED_DIR="${A3SYN_BENCH_SHARED_DIR}")

# Scene SDF (issue 3's target: 128^3 grid over living_room.glb <= 0.6 s for the whole
# `a3syn sdf` process on both cores; Open3D 0.16 RaycastingScene 1.27 s).
add_executable(a3syn_bench_sdf sdf_bench.cpp)
target_link_libraries(a3syn_bench_sdf PRIVATE a3syn_scene a3syn_asset benchmark::benchmark a3syn_warnings)
target_compile_definitions(a3syn_bench_sdf PRIVATE A3SYN_SHARED_DIR="${A3SYN_BENCH_SHARED_DIR}")

# Feature matching (issue 13): the classical extractor and match_features, unguided and
# guided, on the built-in quadruped's walk pair at 256 and 512 px.
add_executable(a3syn_bench_match match_bench.cpp)
target_link_libraries(a3syn_bench_match PRIVATE a3syn_pipeline a3syn_corr a3syn_examples
  benchmark::benchmark a3syn_warnings)
