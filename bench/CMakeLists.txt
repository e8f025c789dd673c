# Google Benchmark micro-benchmarks, added per module

set(A3SYN_BENCH_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "shared data for benchmarks")
add_executable(a3syn_bench_fit bench_fit.cpp)
target_link_libraries(a3syn_bench_fit PRIVATE a3syn_optim a3syn_asset benchmark::benchmark a3syn_warnings)
target_compile_definitions(a3syn_bench_fit PRIVATE A3SYN_SHARED_DIR="${A3SYN_BENCH_SHARED_DIR}")
