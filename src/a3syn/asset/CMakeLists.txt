# The asset model, its readers and writer: one library, below the rig module.
add_library(a3syn_asset
  asset.cpp
  asset_edit.cpp
  triangle_mesh.cpp
  node_order.cpp
  mesh_instances.cpp
  image_decode.cpp
  gltf_json.cpp
  gltf_accessor.cpp
  gltf_reader.cpp
  asset_wire.cpp
  assimp_child.cpp
  assimp_reader.cpp
  assimp_textures.cpp
  fbx_units.cpp
  ply_header.cpp
  load.cpp
  gltf_writer.cpp
)
target_link_libraries(a3syn_asset
  PUBLIC a3syn_core
  PRIVATE assimp::assimp a3syn_warnings)
# stb_image's implementation is compiled in one of our sources (image decoding for textures).
target_include_directories(a3syn_asset SYSTEM PRIVATE ${STB_INCLUDE_DIRS})
