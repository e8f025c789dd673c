# Google Benchmark micro-benchmarks, added per module
set(A3SYN_BENCH_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "shared data for benchmarks")

# Skinning and loading of the shared rigs (issue 2's targets: LBS of ShibaInu <= 40 us,
# load + first skin of a ~1 MB GLB <= 20 ms).
add_executable(a3syn_bench_skinning skinning_bench.cpp)
target_link_libraries(a3syn_bench_skinning PRIVATE a3syn_asset a3syn_rig benchmark::benchmark a3syn_warnings)
target_compile_definitions(a3syn_bench_skinning PRIVATE A3SYN_SHARED_DIR="${A3SYN_BENCH_SHARED_DIR}")
