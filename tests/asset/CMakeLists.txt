a3syn_add_test(a3syn_gltf_reader_tests
  SOURCES gltf_reader_test.cpp reader_errors_test.cpp
  LIBS a3syn_asset a3syn_rig)
a3syn_add_test(a3syn_gltf_writer_tests
  SOURCES gltf_writer_test.cpp gltf_roundtrip_test.cpp assimp_test.cpp assimp_child_test.cpp
  LIBS a3syn_asset a3syn_examples assimp::assimp)
a3syn_add_test(a3syn_examples_tests
  SOURCES examples_test.cpp rig_checks_test.cpp
  LIBS a3syn_asset a3syn_examples)
# The Khronos validator's verdict on written files (skips, naming why, without node or the
# validator; the writer tests above never need it).
a3syn_add_test(a3syn_gltf_validator_tests
  SOURCES gltf_validator_test.cpp
  LIBS a3syn_asset a3syn_examples)
