#pragma once
// A flat, world-space triangle set with materials: what scenes load into and what the
// rasterizer and the scene SDF consume. A posed RiggedAsset converts into one too.
#include <vector>

#include "a3syn/asset/asset.h"

namespace a3syn {

struct TriangleMesh {
  std::vector<Vec3> vertices;          //!< #V world positions
  std::vector<Vec2> uvs;               //!< #V or empty (TEXCOORD of the material's texture)
  std::vector<Vec4> colors;            //!< #V linear RGBA vertex colours or empty
  std::vector<Vec3i> triangles;        //!< #F
  std::vector<int> triangle_material;  //!< #F, index into materials or -1
  std::vector<Material> materials;
  std::vector<Texture> textures;

  std::size_t vertex_count() const { return vertices.size(); }
  std::size_t triangle_count() const { return triangles.size(); }
};

//! Appends b to a (indices, materials and textures re-based).
void append_mesh(TriangleMesh& a, const TriangleMesh& b);

}  // namespace a3syn
