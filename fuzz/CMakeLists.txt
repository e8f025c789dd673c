# libFuzzer targets (clang only: configure with CXX=clang++ -DA3SYN_FUZZ=ON; scripts/fuzz.sh
# does). The libraries get -fsanitize=fuzzer-no-link (coverage) with ASan + UBSan from the top
# CMakeLists; each target links the fuzzer's main.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "A3SYN_FUZZ needs clang (libFuzzer): CXX=clang++ scripts/fuzz.sh")
endif()

function(a3syn_add_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} a3syn_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

a3syn_add_fuzzer(fuzz_gltf a3syn_asset a3syn_rig)
a3syn_add_fuzzer(fuzz_assimp a3syn_asset a3syn_rig)
a3syn_add_fuzzer(fuzz_targets a3syn_optim a3syn_examples)
a3syn_add_fuzzer(fuzz_sdf a3syn_scene)
# The cases reader is one file of pipeline with no pipeline dependencies: compiled in here so
# fuzzing does not build the renderer and the whole pipeline library.
a3syn_add_fuzzer(fuzz_cases a3syn_rig)
target_sources(fuzz_cases PRIVATE ${PROJECT_SOURCE_DIR}/src/a3syn/pipeline/cases.cpp)

add_executable(fuzz_seeds fuzz_seeds.cpp)
# assimp's exporter writes the example rigs (and ../shared's GLBs) as FBX, COLLADA, OBJ, PLY.
target_link_libraries(fuzz_seeds PRIVATE a3syn_asset a3syn_scene a3syn_optim a3syn_examples
  assimp::assimp a3syn_warnings)
