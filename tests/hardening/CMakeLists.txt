# Regression tests for inputs that crashed, hung or silently misbehaved (issue 14).
a3syn_add_test(a3syn_hardening_tests
  SOURCES hardening_test.cpp
  LIBS a3syn_asset a3syn_rig a3syn_scene a3syn_optim)

a3syn_add_test(a3syn_cli_hardening_tests
  SOURCES cli_hardening_test.cpp
  LIBS a3syn_asset a3syn_examples a3syn_optim assimp::assimp)
add_dependencies(a3syn_cli_hardening_tests a3syn)
