# Model backends (DESIGN.md 2, 6): HTTP clients of ComfyUI, /sdapi/v1/img2img and
# OpenAI-compatible chat servers, the terminal and "none" verifiers, record/replay.
# Debian's cpp-httplib is a compiled library found through pkg-config; its flags (TLS, zlib)
# must match the build of that library.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
find_package(OpenSSL REQUIRED)
find_package(ZLIB REQUIRED)  # the CLIP merges file is gzipped

# The built-in ComfyUI graphs are compiled in; editing a JSON file re-runs CMake.
set(graph_dir ${CMAKE_CURRENT_SOURCE_DIR}/graphs)
file(READ ${graph_dir}/flux_controlnet_inpaint.json A3SYN_GRAPH_STAGE1)
file(READ ${graph_dir}/flux_partial_denoise.json A3SYN_GRAPH_STAGE2)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${graph_dir}/flux_controlnet_inpaint.json ${graph_dir}/flux_partial_denoise.json)
configure_file(builtin_graphs.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_graphs.cpp @ONLY)

add_library(a3syn_backends
  backend_config.cpp
  backend_factory.cpp
  backend_status.cpp
  http_client.cpp
  wire_images.cpp
  content_hash.cpp
  comfyui_graph.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/builtin_graphs.cpp
  comfyui_inpainter.cpp
  sdapi_inpainter.cpp
  verdict_parse.cpp
  openai_verifier.cpp
  ask_verifier.cpp
  request_cache.cpp
  clip_tokenizer.cpp
)
target_link_libraries(a3syn_backends
  PUBLIC a3syn_core
  PRIVATE PkgConfig::CPP_HTTPLIB OpenSSL::Crypto ZLIB::ZLIB a3syn_warnings)
