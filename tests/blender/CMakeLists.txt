# Issue 11's acceptance in Blender 3.4 headless (skips without blender): apply's GLB and an
# FBX round trip as an artist opens them.
a3syn_add_test(a3syn_blender_tests
  SOURCES blender_roundtrip_test.cpp
  LIBS a3syn_optim a3syn_examples a3syn_asset a3syn_rig)
add_dependencies(a3syn_blender_tests a3syn)
