// Every file of shared/reference: the asset named in it, sampled at its clip time and skinned,
// must reproduce every vertex within 1e-4 of the posed bounding-box diagonal (issue 2).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "a3syn/asset/gltf_reader.h"
#include "a3syn/core/bounding_box.h"
#include "a3syn/core/file_io.h"
#include "a3syn/rig/clip_sampling.h"
#include "a3syn/rig/forward_kinematics.h"
#include "a3syn/rig/lbs.h"
#include "a3syn/rig/posed_asset.h"
#include "support/shared_data.h"

namespace a3syn {
namespace {

namespace fs = std::filesystem;

TEST(Reference, EveryFileReproduced) {
  A3SYN_REQUIRE_SHARED();
  const fs::path dir = test::shared_dir() / "reference";
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  ASSERT_FALSE(files.empty()) << "no reference files in " << dir;
  std::map<std::string, RiggedAsset> assets;
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.filename().string());
    const nlohmann::json ref = read_json_file(f);
    const std::string name = ref.at("asset").get<std::string>();
    auto it = assets.find(name);
    if (it == assets.end())
      it = assets.emplace(name, read_gltf(test::shared_dir() / "assets" / "rigs" / name)).first;
    const RiggedAsset& asset = it->second;
    const RigState state =
        sample_clip(asset, ref.at("clip").get<std::string>(), ref.at("time").get<double>());
    const SkinningData data = prepare_skinning(asset);
    const std::vector<int> order = topological_order(asset);
    const std::vector<Vec3> verts = skin_asset(asset, data, order, state, Pose{});
    const std::vector<Mat4> world = forward_kinematics(asset, order, state, {});

    // Tolerance from the reference's own posed bounding box.
    std::vector<Vec3> ref_points;
    for (const auto& m : ref.at("meshes"))
      for (const auto& v : m.at("vertices"))
        ref_points.emplace_back(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
    const double diag = bbox_diagonal(ref_points);
    ASSERT_GT(diag, 0.0);
    const double tol = 1e-4 * diag;

    double worst = 0.0;
    std::size_t compared = 0;
    ASSERT_EQ(ref.at("meshes").size(), data.instances.size());
    for (const auto& m : ref.at("meshes")) {
      const int node = m.at("node").get<int>();
      const auto inst = std::find_if(data.instances.begin(), data.instances.end(),
                                     [&](const auto& i) { return i.node == node; });
      ASSERT_NE(inst, data.instances.end()) << "no mesh instance for node " << node;
      ASSERT_EQ(inst->vertex_count, m.at("vertices").size()) << "node " << node;
      for (std::size_t v = 0; v < inst->vertex_count; ++v) {
        const auto& r = m.at("vertices")[v];
        const Vec3 want(r[0].get<double>(), r[1].get<double>(), r[2].get<double>());
        const double err = (verts[inst->first_vertex + v] - want).norm();
        worst = std::max(worst, err);
        ++compared;
        ASSERT_LE(err, tol) << "node " << node << " vertex " << v;
      }
    }
    double worst_joint = 0.0;
    for (const auto& j : ref.at("joints")) {
      const int node = j.at("node").get<int>();
      const auto& p = j.at("position");
      const Vec3 want(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
      const double err = (world.at(node).topRightCorner<3, 1>() - want).norm();
      worst_joint = std::max(worst_joint, err);
      ASSERT_LE(err, tol) << "joint node " << node;
    }
    EXPECT_EQ(ref.at("joints").size(), skin_joint_nodes(asset).size());
    std::printf(
        "[reference] %-34s %6zu vertices  worst %.3e (%.2e of diag %.4g)  joints worst %.3e\n",
        f.filename().string().c_str(), compared, worst, worst / diag, diag, worst_joint);
  }
}

}  // namespace
}  // namespace a3syn
