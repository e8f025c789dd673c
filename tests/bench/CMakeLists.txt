a3syn_add_test(a3syn_bench_harness_tests
  SOURCES match_corruption_test.cpp case_bench_test.cpp match_audit_test.cpp seed_runs_test.cpp
  LIBS a3syn_bench_harness)
