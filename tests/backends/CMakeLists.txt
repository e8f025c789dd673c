# Model backends against loopback HTTP servers started inside the tests (127.0.0.1 only).
a3syn_add_test(a3syn_backends_tests
  SOURCES comfyui_test.cpp sdapi_test.cpp openai_test.cpp cache_test.cpp config_test.cpp
    pipeline_replay_test.cpp
  LIBS a3syn_backends a3syn_pipeline a3syn_examples PkgConfig::CPP_HTTPLIB)

# CLIP's tokenizer against the reference ids of shared/models.
a3syn_add_test(a3syn_clip_tokenizer_tests
  SOURCES clip_tokenizer_test.cpp
  LIBS a3syn_backends ZLIB::ZLIB nlohmann_json::nlohmann_json)

# `a3syn backends` as a user runs it.
a3syn_add_test(a3syn_backends_cli_tests
  SOURCES backends_cli_test.cpp
  LIBS a3syn_core PkgConfig::CPP_HTTPLIB)
target_compile_definitions(a3syn_backends_cli_tests PRIVATE A3SYN_CLI_PATH="$<TARGET_FILE:a3syn>")
add_dependencies(a3syn_backends_cli_tests a3syn)
