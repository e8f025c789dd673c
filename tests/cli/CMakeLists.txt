# Runs the a3syn executable as a user would: exit codes, one-line errors, no partial outputs.
a3syn_add_test(a3syn_cli_tests
  SOURCES cli_errors_test.cpp cli_commands_test.cpp convert_lossless_test.cpp apply_cli_test.cpp
  LIBS a3syn_asset a3syn_rig a3syn_optim a3syn_examples)
add_dependencies(a3syn_cli_tests a3syn)

a3syn_add_test(a3syn_pose_cli_tests
  SOURCES pose_cli_test.cpp
  LIBS a3syn_asset a3syn_examples)
add_dependencies(a3syn_pose_cli_tests a3syn)
