// Issue 11 items 1, 3, 5 from the command line: `apply` writes RESULT.json (fit's or the
// pipeline's) into the asset as the rest TRS and a first one-key action, the scene beside the
// rig; RESULT.json is accepted as fit --initial and by render --result; inspect states sizes
// and the likely unit; check reports a loader failure as a FAIL line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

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
using a3syn::test::run_cli;
using nlohmann::json;

namespace a3syn {
namespace {

struct Files {
  fs::path dir = fs::temp_directory_path() / ("a3syn_apply_" + std::to_string(::getpid()));
  fs::path rig = dir / "quadruped.glb", scene = dir / "stairs.glb", result = dir / "RESULT.json";
  RiggedAsset asset = make_example_quadruped();
  Articulation m{asset, rest_state(asset), degrees_of_freedom(asset)};
  FitParameters p;
  Files() {
    fs::remove_all(dir);
    fs::create_directories(dir);
    write_gltf(asset, rig);
    write_gltf(asset_from_triangle_mesh(make_example_scene("stairs"), "stairs"), scene);
    p = rest_parameters(m, Similarity::from_yaw(0.8, -50.0, Vec3(0.3, 0.2, 0.1)));
    for (int b = 1; b < m.bone_count(); b += 2) p.A[b] = Vec3(0.3, -0.2, 0.25) * (1 + b % 3);
    FitResult r;
    r.parameters = p;
    write_json_file(result, fit_result_to_json(r, m));
  }
  ~Files() { fs::remove_all(dir); }
  std::string q(const fs::path& f) const { return "'" + f.string() + "'"; }
};

//! Largest vertex distance between the file's rest pose and a3syn's skinning of p.
double pose_error(const Files& f, const fs::path& glb, double* diagonal) {
  const RiggedAsset back = load_asset(glb);
  const std::vector<Vec3> want =
      posed_mesh(f.asset, rest_state(f.asset), to_pose(f.m, f.p)).vertices;
  // The scene (if any) comes first in the file: the rig's vertices are the last ones.
  const std::vector<Vec3> got = posed_mesh(back, rest_state(back)).vertices;
  EXPECT_GE(got.size(), want.size());
  double err = 0;
  const std::size_t off = got.size() - want.size();
  for (std::size_t i = 0; i < want.size(); ++i)
    err = std::max(err, (got[off + i] - want[i]).norm());
  *diagonal = bbox_diagonal(want);
  return err;
}

TEST(ApplyCli, FitResultBecomesTheFilesPoseWithTheSceneBeside) {
  const Files f;
  const fs::path out = f.dir / "posed.glb";
  const auto r = run_cli("-q apply " + f.q(f.rig) + " " + f.q(f.result) + " -o " + f.q(out) +
                         " --scene " + f.q(f.scene));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  double diag = 0;
  const double err = pose_error(f, out, &diag);
  EXPECT_LT(err, 1e-5 * diag);
  const RiggedAsset back = load_asset(out);
  ASSERT_EQ(back.clips.size(), 1u);
  EXPECT_EQ(back.clips[0].name, "a3syn_pose");
  ASSERT_EQ(back.roots.size(), 2u);  // scene and armature, neither under the other
  EXPECT_EQ(back.nodes[back.roots[0]].name, "stairs");
  EXPECT_EQ(back.nodes[back.roots[1]].name, "Armature");
  for (const Skin& s : back.skins) EXPECT_EQ(s.skeleton, back.roots[1]);

  const fs::path keep = f.dir / "keep.glb";
  ASSERT_EQ(
      run_cli("-q apply " + f.q(f.rig) + " " + f.q(f.result) + " -o " + f.q(keep) + " --keep-clips")
          .exit_code,
      0);
  const RiggedAsset kept = load_asset(keep);
  ASSERT_EQ(kept.clips.size(), 1 + f.asset.clips.size());
  EXPECT_EQ(kept.clips[0].name, "a3syn_pose");
}

TEST(ApplyCli, PipelineResultJsonIsReadToo) {
  const Files f;
  json A = json::array();
  for (const Vec3& a : f.p.A) A.push_back({a.x(), a.y(), a.z()});
  const fs::path res = f.dir / "result.json";
  write_json_file(
      res,
      {{"format", "a3syn-result/1"},
       {"A_bone_order", A},
       {"T",
        {{"translation", {f.p.T.translation.x(), f.p.T.translation.y(), f.p.T.translation.z()}},
         {"rotation", {f.p.T.rotation.x(), f.p.T.rotation.y(), f.p.T.rotation.z()}},
         {"log_scale", f.p.T.log_scale}}}});
  const fs::path out = f.dir / "posed2.glb";
  const auto r = run_cli("-q apply " + f.q(f.rig) + " " + f.q(res) + " -o " + f.q(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  double diag = 0;
  const double err = pose_error(f, out, &diag);
  EXPECT_LT(err, 1e-5 * diag);
}

TEST(ApplyCli, ResultIsAPlacementAndRendersAndBadUseIsOneLine) {
  const Files f;
  const Articulation m(f.asset, rest_state(f.asset), degrees_of_freedom(f.asset));
  const FitParameters back = parse_placement(read_json_file(f.result), m, "RESULT.json");
  for (std::size_t b = 0; b < f.p.A.size(); ++b) EXPECT_LT((back.A[b] - f.p.A[b]).norm(), 1e-12);
  EXPECT_LT((back.T.rotation - f.p.T.rotation).norm(), 1e-12);
  EXPECT_NEAR(back.T.log_scale, f.p.T.log_scale, 1e-12);

  const fs::path png = f.dir / "view.png";
  auto r = run_cli("-q render --object " + f.q(f.rig) + " --result " + f.q(f.result) +
                   " --image-size 64 -o " + f.q(png));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(png));
  r = run_cli("render --object " + f.q(f.rig) + " --result " + f.q(f.result) + " --clip walk -o " +
              f.q(f.dir / "x.png"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(test::line_count(r.err), 1) << r.err;
  // The output must be glTF, and the result must fit the rig.
  r = run_cli("apply " + f.q(f.rig) + " " + f.q(f.result) + " -o " + f.q(f.dir / "x.png"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  const fs::path placement = f.dir / "placement.json";
  write_json_file(placement, {{"translation", {0, 0, 0}}});
  r = run_cli("apply " + f.q(f.rig) + " " + f.q(placement) + " -o " + f.q(f.dir / "x.glb"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("not a result"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(f.dir / "x.glb"));
}

TEST(ApplyCli, RenderWarnsWhenObjectAndSceneSizesDifferAndSizeFixesIt) {
  const Files f;
  const std::string base = "render --object " + f.q(f.rig) + " --scene " + f.q(f.scene) +
                           " --image-size 48 -o " + f.q(f.dir / "v.png");
  auto r = run_cli(base + " --size 500 --at 0,0,0");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("differ in size"), std::string::npos) << r.err;
  r = run_cli(base + " --size 0.6 --yaw 90 --at 0,0,0");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("differ in size"), std::string::npos) << r.err;
}

TEST(InspectCli, PrintsBoxHeightAndLikelyUnit) {
  const Files f;
  auto r = run_cli("inspect --json " + f.q(f.rig));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  const BoundingBox box = bounding_box(posed_mesh(f.asset, rest_state(f.asset)).vertices);
  EXPECT_NEAR(j["bounding_box"]["height"].get<double>(), box.size().y(), 1e-5);
  EXPECT_EQ(j["bounding_box"]["likely_unit"], "m");
  r = run_cli("inspect " + f.q(f.rig));
  EXPECT_NE(r.out.find("likely in m"), std::string::npos) << r.out;
  A3SYN_REQUIRE_SHARED("assets/rigs/KhronosFox.glb");
  r = run_cli("inspect " + f.q(test::shared_dir() / "assets/rigs/KhronosFox.glb"));
  EXPECT_NE(r.out.find("likely in cm"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("copyright  CC-BY"), std::string::npos) << r.out;
}

TEST(CheckCli, ReportsLoaderFailureAndMissingSkinAsFailLines) {
  const Files f;
  auto r = run_cli("check " + f.q(f.scene));
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_NE(r.out.find("FAIL"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("skin"), std::string::npos) << r.out;
  // A truncated GLB: the loader's reason is a FAIL line, the exit is the unusable-rig one.
  const fs::path bad = f.dir / "truncated.glb";
  {
    const std::vector<std::uint8_t> bytes = read_file_bytes(f.rig);
    std::ofstream(bad, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size() / 2));
  }
  r = run_cli("check " + f.q(bad));
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_NE(r.out.find("FAIL  load"), std::string::npos) << r.out;
  r = run_cli("check --json " + f.q(bad));
  EXPECT_EQ(json::parse(r.out)["status"], "FAIL") << r.out;
}

}  // namespace
}  // namespace a3syn
