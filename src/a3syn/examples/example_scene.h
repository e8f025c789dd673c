#pragma once
// The built-in scene kit, made in code, metres, Y up: ground, stairs, box, chair, fence, tree
// trunk.
#include <string>
#include <vector>

#include "a3syn/asset/triangle_mesh.h"

namespace a3syn {

TriangleMesh make_ground(double half_size = 5.0);
TriangleMesh make_box(const Vec3& min, const Vec3& max, const Vec4& color);
TriangleMesh make_stairs(int steps = 4, double step_height = 0.17, double step_depth = 0.3,
                         double width = 1.2);
TriangleMesh make_chair();
TriangleMesh make_fence(double length = 3.0);
TriangleMesh make_tree_trunk(double height = 3.0, double radius = 0.25);

//! Names accepted by make_example_scene: "meadow" (ground), "stairs", "box", "chair", "fence",
//! "tree".
std::vector<std::string> example_scene_names();
//! Ground plus the named prop; InvalidInput listing the names for an unknown one.
TriangleMesh make_example_scene(const std::string& name);

}  // namespace a3syn
