a3syn_add_test(a3syn_pipeline_tests
  SOURCES pieces_test.cpp posed_glb_test.cpp inpainter_source_test.cpp pipeline_run_test.cpp
    pipeline_dof_test.cpp pipeline_contact_test.cpp feature_correspondence_test.cpp
    images_source_test.cpp oracle_relight_test.cpp result_check_test.cpp pipeline_guard_test.cpp
    run_directory_test.cpp
  LIBS a3syn_pipeline a3syn_examples a3syn_asset a3syn_bench_harness)
# The report's viewer in headless Chromium (skips visibly without node, chromium, tools/viewer).
a3syn_add_test(a3syn_viewer_tests
  SOURCES report_viewer_test.cpp
  LIBS a3syn_pipeline a3syn_examples a3syn_asset)
