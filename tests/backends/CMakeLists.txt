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
add_dependencies(a3syn_backends_cli_tests a3syn)

# The TorchScript backends: with libtorch, against tiny models that
# tools/make_tiny_torch_models.py makes at build time with Debian's python3-torch (the test
# says so and skips those checks when that Python has no torch); without, their messages.
a3syn_add_test(a3syn_torch_tests
  SOURCES torch_backends_test.cpp
  LIBS a3syn_torch_backends a3syn_examples nlohmann_json::nlohmann_json)
set(tiny_models "")
if(A3SYN_HAVE_TORCH)
  execute_process(COMMAND /usr/bin/python3 -c "import torch" RESULT_VARIABLE torch_py
    OUTPUT_QUIET ERROR_QUIET)
  if(torch_py EQUAL 0)
    set(tiny_models ${CMAKE_CURRENT_BINARY_DIR}/tiny_torch_models)
    set(script ${PROJECT_SOURCE_DIR}/tools/make_tiny_torch_models.py)
    add_custom_command(OUTPUT ${tiny_models}/expected.json
      COMMAND /usr/bin/python3 ${script} ${tiny_models}
        ${PROJECT_SOURCE_DIR}/../shared/models/clip_token_vectors.json
      DEPENDS ${script}
      COMMENT "tiny TorchScript models for the libtorch tests")
    add_custom_target(a3syn_tiny_torch_models DEPENDS ${tiny_models}/expected.json)
    add_dependencies(a3syn_torch_tests a3syn_tiny_torch_models)
  else()
    message(STATUS "a3syn: /usr/bin/python3 has no torch (python3-torch): libtorch tests skip")
  endif()
endif()
target_compile_definitions(a3syn_torch_tests PRIVATE
  A3SYN_TEST_HAVE_TORCH=$<BOOL:${A3SYN_HAVE_TORCH}> A3SYN_TINY_MODELS="${tiny_models}")
add_dependencies(a3syn_torch_tests a3syn)

# The same stand-ins as a program on fixed ports, for the README's model-server examples
# (tests/CMakeLists.txt readme_examples).
# a3syn_warnings like every a3syn target: C++20 (clang 14's default is C++14, so CI's clang
# build failed here), our warnings, and the sanitizers of a sanitized build.
add_executable(a3syn_fake_model_servers fake_model_servers.cpp)
target_link_libraries(a3syn_fake_model_servers PRIVATE a3syn_backends a3syn_pipeline
  PkgConfig::CPP_HTTPLIB a3syn_warnings)
