// Issue 11's acceptance in Blender 3.4 (headless): `a3syn apply`'s GLB opens in the solved pose
// (Blender's evaluated vertices within 1e-4 of the bounding box diagonal of a3syn's own
// skinning), with every bone in the armature, the pose action active and the scene mesh not
// parented to the rig; the same for an FBX that Blender exported (centimetres) and a3syn read.
// One Blender launch per check; skips visibly without blender or ../shared.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "a3syn/asset/asset_edit.h"
#include "a3syn/asset/gltf_writer.h"
#include "a3syn/asset/load.h"
#include "a3syn/core/bounding_box.h"
#include "a3syn/core/file_io.h"
#include "a3syn/examples/example_quadruped.h"
#include "a3syn/examples/example_scene.h"
#include "a3syn/optim/fit_pose.h"
#include "a3syn/optim/targets_io.h"
#include "a3syn/rig/posed_asset.h"
#include "a3syn/rig/posed_mesh.h"
#include "support/run_cli.h"
#include "support/shared_data.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace a3syn {
namespace {

bool have_blender() { return std::system("command -v blender >/dev/null 2>&1") == 0; }

#define REQUIRE_BLENDER()                                                                       \
  do {                                                                                          \
    if (!have_blender())                                                                        \
      GTEST_SKIP() << "blender not found (Debian's blender 3.4; scripts/setup.sh installs it)"; \
  } while (0)

using test::temp_dir;

//! Removes a test's folder, or keeps it (and says where) when the test failed, so that the
//! files Blender read can be looked at.
void clean_up(const fs::path& dir) {
  if (::testing::Test::HasFailure())
    std::printf("kept %s for a look\n", dir.c_str());
  else
    fs::remove_all(dir);
}

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

//! Runs tests/blender/blender_check.py in Blender and returns its A3SYN_RESULT line's JSON.
json run_blender(const std::string& args, const fs::path& dir) {
  const fs::path log = dir / "blender.log";
  const std::string cmd = "blender -b --factory-startup --python " +
                          q(test::source_dir() / "tests/blender/blender_check.py") + " -- " + args +
                          " >" + q(log) + " 2>&1 </dev/null";
  const int status = std::system(cmd.c_str());
  const std::string out = test::slurp(log);
  EXPECT_EQ(status, 0) << out;
  const std::size_t at = out.rfind("A3SYN_RESULT ");
  if (at == std::string::npos) {
    ADD_FAILURE() << "no result from blender:\n" << out;
    return json::object();
  }
  const std::size_t end = out.find('\n', at);
  return json::parse(out.substr(at + 13, end == std::string::npos ? end : end - at - 13));
}

//! A pose that is nowhere near the rest pose or any clip: a third of the bones turned by
//! 0.35-0.6 rad about varied axes, the object turned, scaled and moved.
FitParameters some_pose(const Articulation& m) {
  FitParameters p = rest_parameters(m, Similarity::from_yaw(1.3, 35.0, Vec3(0.2, 0.1, -0.3)));
  for (int b = 0; b < m.bone_count(); b += 3)
    p.A[b] =
        (0.35 + 0.05 * (b % 6)) * Vec3(b % 2 ? 1.0 : 0.3, 0.5, b % 3 ? -0.4 : 0.8).normalized();
  return p;
}

struct ApplyCheck {
  fs::path asset;  //!< the file `apply` reads
  std::string label;
};

//! apply + Blender import; asserts what issue 11 asks of the result.
void check_apply_in_blender(const ApplyCheck& c, const fs::path& dir) {
  const RiggedAsset asset = load_asset(c.asset);
  const Articulation model(asset, rest_state(asset), degrees_of_freedom(asset));
  const FitParameters p = some_pose(model);
  FitResult r;
  r.parameters = p;
  const fs::path result = dir / "RESULT.json";
  write_json_file(result, fit_result_to_json(r, model));
  // The scene: the built-in stairs, written as a file as a user would have it.
  const fs::path scene = dir / "stairs.glb";
  write_gltf(asset_from_triangle_mesh(make_example_scene("stairs"), "stairs"), scene);
  const fs::path posed = dir / "posed.glb";
  const test::CliResult run = test::run_cli("-q apply " + q(c.asset) + " " + q(result) + " -o " +
                                            q(posed) + " --scene " + q(scene));
  ASSERT_EQ(run.exit_code, 0) << run.err;

  // a3syn's own skinning of the solved pose is the reference.
  const std::vector<Vec3> want = posed_mesh(asset, rest_state(asset), to_pose(model, p)).vertices;
  json flat = json::array();
  for (const Vec3& v : want) flat.insert(flat.end(), {v.x(), v.y(), v.z()});
  const fs::path ref = dir / "reference.json";
  write_json_file(ref, {{"vertices", flat}, {"not_rig", {"stairs"}}});
  const double diagonal = bbox_diagonal(want);

  const json b = run_blender("import " + q(posed) + " " + q(ref), dir);
  std::printf("[%s] Blender: %s\n", c.label.c_str(), b.dump().substr(0, 600).c_str());
  ASSERT_TRUE(b.contains("armatures")) << b.dump();
  ASSERT_EQ(b["armatures"].size(), 1u) << b.dump();
  const json& arm = b["armatures"][0];
  // Blender names an imported action after the animation (and the object, when several are
  // animated): it must be the pose's, not a clip's.
  EXPECT_TRUE(arm["action"].is_string() &&
              arm["action"].get<std::string>().rfind("a3syn_pose", 0) == 0)
      << "Blender made another action active: " << arm["action"];
  std::set<std::string> bones;
  for (const json& n : arm["bones"]) bones.insert(n.get<std::string>());
  for (int node : skin_joint_nodes(asset))
    EXPECT_TRUE(bones.count(asset.nodes[node].name))
        << "bone " << asset.nodes[node].name << " missing from Blender's armature";
  bool saw_scene = false;
  for (const json& m : b["meshes"])
    if (m["name"].get<std::string>().rfind("stairs", 0) == 0) {
      saw_scene = true;
      EXPECT_FALSE(m["under_armature"].get<bool>()) << "scene mesh parented to the rig: " << m;
      EXPECT_FALSE(m["skinned"].get<bool>()) << m;
    }
  EXPECT_TRUE(saw_scene) << "no scene mesh in Blender: " << b["meshes"];
  ASSERT_TRUE(b.contains("distance_to_reference")) << b.dump();
  const double to = b["distance_to_reference"], from = b["distance_from_reference"];
  std::printf(
      "[%s] %d Blender vertices vs %zu a3syn: max distance %.3g / %.3g of diagonal %.4g "
      "(%.2g, %.2g of it)\n",
      c.label.c_str(), b["vertex_count"].get<int>(), want.size(), to, from, diagonal, to / diagonal,
      from / diagonal);
  EXPECT_LE(to, 1e-4 * diagonal) << "Blender's pose is not the solved one";
  EXPECT_LE(from, 1e-4 * diagonal) << "Blender's pose is not the solved one";
}

TEST(BlenderRoundTrip, ApplyOfTheExampleQuadrupedOpensInThePose) {
  REQUIRE_BLENDER();
  const fs::path dir = temp_dir("a3syn_blender_example");
  const fs::path glb = dir / "quadruped.glb";
  write_gltf(make_example_quadruped(), glb);
  check_apply_in_blender({glb, "example"}, dir);
  clean_up(dir);
}

// ShibaInu's skeleton roots (Body and four weighted IK controllers) hang under AnimalArmature,
// which is no joint: apply names it the skin's skeleton so that Blender's "guess original bind
// pose" rebuilds every root's bind pose from the inverse bind matrices (pipeline/posed_glb.cpp).
// Naming the armature root above it left those bind poses at the posed TRS: 0.23% of the
// diagonal off.
TEST(BlenderRoundTrip, ApplyOfShibaInuOpensInThePose) {
  REQUIRE_BLENDER();
  A3SYN_REQUIRE_SHARED("assets/rigs/ShibaInu.glb");
  const fs::path dir = temp_dir("a3syn_blender_shiba");
  check_apply_in_blender({test::shared_dir() / "assets/rigs/ShibaInu.glb", "ShibaInu"}, dir);
  clean_up(dir);
}

// Blender's FBX says UnitScaleFactor 1 (centimetres) with its objects scaled by 100; assimp's
// exporter writes the same settings for metres, so the reader applies the unit to every FBX
// but assimp's (asset/fbx_units.h; tests/asset/assimp_test.cpp's fixtures keep their size).
TEST(BlenderRoundTrip, FbxInCentimetresReadsAtItsSizeAndAppliesInBlender) {
  REQUIRE_BLENDER();
  const fs::path dir = temp_dir("a3syn_blender_fbx");
  const fs::path glb = dir / "quadruped.glb", fbx = dir / "quadruped.fbx";
  const RiggedAsset quad = make_example_quadruped();
  write_gltf(quad, glb);
  // Blender's FBX defaults: UnitScaleFactor 1 (centimetres), the objects scaled by 100.
  run_blender("fbx " + q(glb) + " " + q(fbx), dir);
  ASSERT_TRUE(fs::exists(fbx));
  const double want = bbox_diagonal(posed_mesh(quad, rest_state(quad)).vertices);
  const RiggedAsset read = load_asset(fbx);
  const double got = bbox_diagonal(posed_mesh(read, rest_state(read)).vertices);
  std::printf("[fbx] rest diagonal: glTF %.4g, FBX via a3syn %.4g\n", want, got);
  // Blender writes the FBX's bind pose, a little off the glTF rest pose (2% here); without
  // the unit scale the ratio is 100.
  EXPECT_NEAR(got / want, 1.0, 0.05) << "the FBX unit scale is not applied";
  check_apply_in_blender({fbx, "fbx"}, dir);
  clean_up(dir);
}

}  // namespace
}  // namespace a3syn
