add_executable(a3syn
  main.cpp
  cli_util.cpp
  cmd_inspect.cpp
  cmd_check.cpp
  cmd_skin.cpp
  cmd_convert.cpp
  cmd_demo.cpp
  cmd_sdf.cpp
  cmd_render.cpp
  cmd_fit.cpp
  cmd_bench.cpp
  cmd_bench_sdf.cpp
  cmd_bench_raster.cpp
  cmd_bench_fit.cpp
  cmd_bench_case.cpp
  cmd_bench_cases.cpp
  cmd_backends.cpp
  backend_options.cpp
  render_inputs.cpp
  terminal_progress.cpp
  cmd_pose.cpp
  pose_backends.cpp
  pose_options.cpp
  cmd_apply.cpp
  matching_flags.cpp
  placement_flags.cpp
)
target_link_libraries(a3syn PRIVATE
  a3syn_asset a3syn_rig a3syn_scene a3syn_render a3syn_optim a3syn_pipeline a3syn_examples a3syn_bench_harness a3syn_backends a3syn_torch_backends
  CLI11::CLI11 a3syn_warnings)
# The report's 3D viewer copies three.js from the npm package scripts/setup.sh installs here.
target_compile_definitions(a3syn PRIVATE A3SYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
