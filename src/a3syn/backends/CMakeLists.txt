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

# TorchScript backends (issue 13), on when libtorch is found (Debian: libtorch-dev); only this
# library sees torch's headers, so the rest builds the same with or without it.
set(A3SYN_TORCH AUTO CACHE STRING "TorchScript backends: AUTO (when libtorch is found), ON, OFF")
set_property(CACHE A3SYN_TORCH PROPERTY STRINGS AUTO ON OFF)
set(A3SYN_HAVE_TORCH OFF)
if(NOT A3SYN_TORCH STREQUAL "OFF")
  find_package(Torch QUIET)
  if(Torch_FOUND)
    set(A3SYN_HAVE_TORCH ON)
  elseif(A3SYN_TORCH STREQUAL "ON")
    message(FATAL_ERROR "A3SYN_TORCH=ON but libtorch was not found (apt-get install libtorch-dev)")
  endif()
endif()
set(A3SYN_HAVE_TORCH ${A3SYN_HAVE_TORCH} CACHE INTERNAL "libtorch linked")
# The TorchScript plugin links objects of these three; they are position-independent in every
# build, so a build without libtorch compiles them with the same command line (ccache hits).
set_target_properties(a3syn_core a3syn_corr a3syn_backends PROPERTIES
  POSITION_INDEPENDENT_CODE ON)
if(A3SYN_HAVE_TORCH)
  message(STATUS "a3syn: libtorch found (${Torch_VERSION}): TorchScript backends on")
  # libtorch lives in a plugin loaded on first use (torch_loader.cpp): linked into a3syn it
  # cost every command about 0.65 s of CPU and 170 MB before main(). The plugin carries its
  # own copies of the few objects it needs from core, corr and backends (position-independent,
  # below).
  add_library(a3syn_torch_plugin MODULE torch_backends.cpp)
  set_target_properties(a3syn_torch_plugin PROPERTIES OUTPUT_NAME a3syn_torch)
  target_link_libraries(a3syn_torch_plugin PRIVATE ${TORCH_LIBRARIES} a3syn_backends a3syn_corr
    a3syn_core a3syn_warnings)
  target_link_options(a3syn_torch_plugin PRIVATE -Wl,--no-undefined)
  add_library(a3syn_torch_backends torch_loader.cpp)
  target_compile_definitions(a3syn_torch_backends
    PRIVATE A3SYN_TORCH_PLUGIN_PATH="$<TARGET_FILE:a3syn_torch_plugin>")
  target_link_libraries(a3syn_torch_backends PRIVATE ${CMAKE_DL_LIBS})
  add_dependencies(a3syn_torch_backends a3syn_torch_plugin)
else()
  message(STATUS "a3syn: libtorch not found or A3SYN_TORCH=OFF: TorchScript backends off")
  add_library(a3syn_torch_backends torch_unavailable.cpp)
endif()
target_link_libraries(a3syn_torch_backends
  PUBLIC a3syn_backends a3syn_corr a3syn_pipeline
  PRIVATE a3syn_warnings)
