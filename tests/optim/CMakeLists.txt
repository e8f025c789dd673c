a3syn_add_test(a3syn_optim_tests
  SOURCES gradient_test.cpp fit_test.cpp asset_fit_test.cpp sdf_fit_test.cpp translation_test.cpp
  LIBS a3syn_optim a3syn_asset a3syn_examples a3syn_bench_harness)

# End-to-end runs of the a3syn binary (fit, bench speed fit).
a3syn_add_test(a3syn_fit_cli_tests
  SOURCES fit_cli_test.cpp
  LIBS a3syn_core)
add_dependencies(a3syn_fit_cli_tests a3syn)
