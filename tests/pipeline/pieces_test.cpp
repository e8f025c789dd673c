// The pipeline's small parts: the clip keyword map, placement, the epsilon filter and its
// scaling, fit parameters to a pose, the cases reader.
#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "a3syn/core/errors.h"
#include "a3syn/examples/example_quadruped.h"
#include "a3syn/examples/example_scene.h"
#include "a3syn/optim/fit_pose.h"
#include "a3syn/optim/view_filter.h"
#include "a3syn/pipeline/cases.h"
#include "a3syn/pipeline/clip_choice.h"
#include "a3syn/pipeline/correspondence.h"
#include "a3syn/pipeline/pipeline.h"
#include "a3syn/pipeline/pipeline_presets.h"
#include "a3syn/pipeline/placement.h"
#include "a3syn/rig/forward_kinematics.h"
#include "a3syn/rig/posed_asset.h"
#include "a3syn/rig/posed_mesh.h"

using namespace a3syn;

namespace {
const std::vector<std::string> kAnimal{"Attack", "Death",  "Eating",      "Gallop", "Gallop_Jump",
                                       "Idle",   "Idle_2", "Jump_ToIdle", "Walk"};
}

TEST(ClipChoice, KeywordMapPicksTheDocumentedClips) {
  EXPECT_EQ(kAnimal[pick_clip(kAnimal, "A shiba inu grazing on fresh grass").clip], "Eating");
  EXPECT_EQ(kAnimal[pick_clip(kAnimal, "lowering its head to graze").clip],
            "Eating");  // not "Death"
  EXPECT_EQ(kAnimal[pick_clip(kAnimal, "a horse galloping across a field").clip], "Gallop");
  EXPECT_EQ(kAnimal[pick_clip(kAnimal, "a fox running").clip], "Gallop");
  // Shortest name containing "jump", file order on ties.
  EXPECT_EQ(kAnimal[pick_clip(kAnimal, "jumping over a fence").clip], "Gallop_Jump");
  EXPECT_EQ(kAnimal[pick_clip(kAnimal, "a husky lying on the floor").clip], "Death");
  EXPECT_EQ(kAnimal[pick_clip(kAnimal, "walking across a bridge").clip], "Walk");
  const ClipPick p = pick_clip(kAnimal, "a deer standing alert");
  EXPECT_EQ(kAnimal[p.clip], "Idle");
  EXPECT_TRUE(p.fallback);
  EXPECT_NE(p.reason.find("Idle"), std::string::npos) << p.reason;
}

TEST(ClipChoice, MissingClipFallsBackAndSaysWhich) {
  const std::vector<std::string> names{"walk", "graze", "sit", "jump"};
  const ClipPick p = pick_clip(names, "a dog sleeping by the fire");
  EXPECT_TRUE(p.fallback);
  EXPECT_EQ(p.clip, 0);
  EXPECT_NE(p.reason.find("sleeping"), std::string::npos) << p.reason;
  EXPECT_NE(p.reason.find("'walk'"), std::string::npos) << p.reason;
  EXPECT_EQ(names[pick_clip(names, "a dog sitting").clip], "sit");
  EXPECT_EQ(pick_clip({}, "anything").clip, -1);
}

TEST(Placement, BottomCentreLandsOnTheLocation) {
  const std::vector<Vec3> rest{{-1, 2, -0.5}, {3, 4, 0.5}, {0, 3, 0}};
  PlacementOptions o;
  o.location = Vec3(10, 1, -2);
  o.size = 2.0;  // longest side 4 -> scale 0.5
  o.yaw_deg = 90;
  const Similarity T = place_object(rest, o);
  EXPECT_NEAR(T.scale(), 0.5, 1e-12);
  Vec3 lo = Vec3::Constant(1e9), hi = -lo;
  for (const Vec3& p : rest) {
    lo = lo.cwiseMin(T.apply(p));
    hi = hi.cwiseMax(T.apply(p));
  }
  EXPECT_NEAR(lo.y(), 1.0, 1e-12);
  EXPECT_NEAR((lo.x() + hi.x()) / 2, 10.0, 1e-12);
  EXPECT_NEAR((lo.z() + hi.z()) / 2, -2.0, 1e-12);
  // Yaw 90: the object's long X side now runs along Z.
  EXPECT_NEAR(hi.z() - lo.z(), 2.0, 1e-9);
  o.size = -1;
  EXPECT_THROW(place_object(rest, o), InvalidInput);
}

TEST(Placement, OutsideTheSceneIsAnErrorAndSizeMismatchAWarning) {
  const TriangleMesh scene = make_example_scene("meadow");
  const std::vector<Vec3> small{{0, 0, 0}, {0.5, 0.3, 0.2}};
  EXPECT_TRUE(check_placement(small, scene, Vec3::Zero(), "--at").warnings.empty());
  try {
    check_placement(small, scene, Vec3(40, 0, 0), "--at");
    FAIL() << "no error for a location outside the scene";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("--at"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("outside the scene"), std::string::npos) << e.what();
  }
  const std::vector<Vec3> dog{{0, 0, 0}, {0.7, 0.5, 0.2}};  // 14x smaller than the meadow: fine
  EXPECT_TRUE(check_placement(dog, scene, Vec3::Zero(), "--at").warnings.empty());
  const std::vector<Vec3> huge{{-60, 0, -60}, {60, 50, 60}};
  const PlacementCheck c = check_placement(huge, scene, Vec3::Zero(), "--at");
  ASSERT_EQ(c.warnings.size(), 1u);
  EXPECT_NE(c.warnings[0].find("--size"), std::string::npos) << c.warnings[0];
}

TEST(ViewFilter, StatusAndScaledEpsilon) {
  const ViewFilterResult ok = filter_views({10, 2000, 999.9}, {1000.0, 0.0});
  EXPECT_EQ(ok.status, ViewFilterStatus::ok);
  EXPECT_EQ(ok.kept, (std::vector<bool>{true, false, true}));
  const ViewFilterResult none = filter_views({1000, 5000}, {});
  EXPECT_EQ(none.status, ViewFilterStatus::none_passed);
  EXPECT_EQ(none.kept, (std::vector<bool>{false, false}));
  Stage2Config c;
  EXPECT_DOUBLE_EQ(scaled_epsilon(c, 512), 1000.0);
  EXPECT_DOUBLE_EQ(scaled_epsilon(c, 256), 250.0);
  EXPECT_DOUBLE_EQ(scaled_epsilon(c, 1024), 4000.0);
  EXPECT_DOUBLE_EQ(round_gamma(c, 0), 0.8);
  EXPECT_DOUBLE_EQ(round_gamma(c, 1), 0.7);
  EXPECT_DOUBLE_EQ(round_gamma(c, 2), 0.6);
}

TEST(Presets, PaperIsTheStructDefaultsAndRobustChangesOnlyItsTableRows) {
  const nlohmann::json paper = options_json(pipeline_options(Preset::paper));
  EXPECT_EQ(paper, options_json(PipelineOptions{}));
  const nlohmann::json robust = options_json(pipeline_options(Preset::robust));
  std::set<std::string> changed;
  for (const nlohmann::json& op : nlohmann::json::diff(paper, robust))
    changed.insert(op["path"].get<std::string>());
  const std::set<std::string> want = {"/preset",
                                      "/correspondence/center",
                                      "/correspondence/filter_passes",
                                      "/correspondence/min_vertices",
                                      "/stage2/keep_ratio",
                                      "/stage1/fixed_depth",
                                      "/loss/contact_pull"};
  EXPECT_EQ(changed, want);
  // Applying a preset sets every field it governs, whatever they were before.
  PipelineOptions o = pipeline_options(Preset::robust);
  o.image_size = 64;
  apply_preset(Preset::paper, o);
  EXPECT_EQ(o.contact.rule, ContactPull::always);
  EXPECT_FALSE(o.stage1.fixed_depth);
  EXPECT_EQ(o.image_size, 64);
  EXPECT_EQ(pipeline_options().preset, default_preset);
}

// features = robust plus the guards against wrong matches; any preset applied after it takes
// them off again.
TEST(Presets, FeaturesIsRobustWithTheGuards) {
  const nlohmann::json robust = options_json(pipeline_options(Preset::robust));
  const nlohmann::json features = options_json(pipeline_options(Preset::features));
  std::set<std::string> changed;
  for (const nlohmann::json& op : nlohmann::json::diff(robust, features))
    changed.insert(op["path"].get<std::string>());
  const std::set<std::string> want = {"/preset",
                                      "/trim/factor",
                                      "/refuse_ratio",
                                      "/stage1/rematch",
                                      "/stage2/rematch",
                                      "/stage2/epsilon",
                                      "/stage2/epsilon_scaled",
                                      "/correspondence/verify",
                                      "/correspondence/tau"};
  EXPECT_EQ(changed, want);
  EXPECT_EQ(features["preset"], "features");
  EXPECT_EQ(features["trim"]["factor"], 3.0);
  EXPECT_EQ(features["refuse_ratio"], 2.0);
  EXPECT_EQ(features["stage1"]["rematch"], 4);
  EXPECT_EQ(features["stage2"]["rematch"], 2);
  EXPECT_EQ(features["stage2"]["epsilon"], 3000.0);
  EXPECT_EQ(features["correspondence"]["verify"]["inlier_px"], 10.0);
  EXPECT_EQ(features["correspondence"]["tau"], 0.25);
  EXPECT_EQ(feature_match_options(Preset::features).rematch_search_px, 24.0);
  EXPECT_EQ(feature_match_options(Preset::robust).rematch_search_px, 0.0);
  EXPECT_EQ(preset_from_name("features"), Preset::features);
  EXPECT_EQ(preset_name(Preset::features), "features");
  PipelineOptions o = pipeline_options(Preset::features);
  apply_preset(Preset::robust, o);
  EXPECT_EQ(options_json(o), robust);
}

TEST(FitPose, BoneOrderToNodeOrderAndTheSameMesh) {
  const RiggedAsset rig = make_example_quadruped();
  const Articulation model(rig, rest_state(rig));
  const std::vector<int>& bones = model.bone_node();
  EXPECT_EQ(bones, skin_joint_nodes(rig));
  FitParameters p = rest_parameters(model, Similarity::from_yaw(2.0, 30, Vec3(1, 2, 3)));
  for (std::size_t b = 0; b < bones.size(); ++b) p.A[b] = Vec3(0.01 * b, -0.02, 0.03 * (b % 3));
  const Pose pose = to_pose(model, p);
  ASSERT_EQ(pose.rotations.size(), rig.nodes.size());
  for (std::size_t b = 0; b < bones.size(); ++b) EXPECT_EQ(pose.rotations[bones[b]], p.A[b]);
  const SkinningData data = prepare_skinning(rig);
  const std::vector<Vec3> ref =
      skin_asset(rig, data, topological_order(rig), rest_state(rig), pose);
  const TriangleMesh m = posed_mesh(rig, rest_state(rig), model, p);
  ASSERT_EQ(m.vertices.size(), ref.size());
  double err = 0;
  for (std::size_t v = 0; v < ref.size(); ++v) err = std::max(err, (m.vertices[v] - ref[v]).norm());
  EXPECT_LT(err, 1e-12);
  EXPECT_EQ(m.triangles.size(), data.triangles.size());
  p.A.pop_back();
  EXPECT_THROW(to_pose(model, p), InvalidInput);
}

TEST(Cases, ReaderNeverReturnsTheTargetAndNamesBadFields) {
  const std::filesystem::path f = std::filesystem::temp_directory_path() / "a3syn_cases_test.json";
  {
    std::ofstream o(f);
    o << R"({"format":"a3syn-cases/1","cases":[{"id":"a","object":"r/o.glb","scene":"s.glb",
      "prompt":"a dog","location":[1,2,3],"initial":{"scale":2,"yaw_deg":90,"translation":[1,0,0]},
      "target":{"clip":"walk","time":0.5,"scale":2,"yaw_deg":0,"translation":[0,0,0]}},
      {"id":"b","object":"o.glb","scene":"s.glb","prompt":"x","location":[0,0],"initial":{}}]})";
  }
  const CaseInputs c = read_case(f, "/root", "a");
  EXPECT_EQ(c.object, std::filesystem::path("/root/r/o.glb"));
  EXPECT_EQ(c.prompt, "a dog");
  EXPECT_EQ(c.location, Vec3(1, 2, 3));
  EXPECT_NEAR(c.initial.scale(), 2.0, 1e-12);
  const CaseTarget t = read_case_target(f, "a");
  EXPECT_EQ(t.clip, "walk");
  EXPECT_DOUBLE_EQ(t.time, 0.5);
  try {
    read_case(f, "/root", "b");
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("'location'"), std::string::npos) << e.what();
  }
  try {
    read_case(f, "/root", "zzz");
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("cases: a, b"), std::string::npos) << e.what();
  }
  std::filesystem::remove(f);
}

// Found by fuzz_cases: a 'format' that is no string made nlohmann's value() throw its own
// type_error out of the reader (an uncaught exception under the fuzzer).
TEST(Cases, AFormatThatIsNoStringIsBadInput) {
  for (const char* format : {"[1]", "{}", "2", "null"}) {
    const nlohmann::json j =
        nlohmann::json::parse(std::string(R"({"format":)") + format + R"(,"cases":[]})");
    EXPECT_THROW(case_from_json(j, "c.json", "/root", "a"), InvalidInput) << format;
  }
}

TEST(IdsCorrespondence, MatchesVerticesSeenInBothImages) {
  const std::vector<std::uint8_t> seen{1, 1, 0, 1};
  VertexPixels prop{{{1, 1}, {2, 2}, {3, 3}, {4, 4}}, {1, 0, 1, 1}};
  CorrespondenceInput in;
  in.render_visible = &seen;
  in.proposal_vertices = &prop;
  IdsCorrespondence ids;
  const std::vector<VertexMatch> m = ids.match(in);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].vertex, 0);
  EXPECT_EQ(m[1].vertex, 3);
  EXPECT_EQ(m[1].pixel, Vec2(4, 4));
  in.proposal_vertices = nullptr;
  EXPECT_THROW(ids.match(in), InvalidInput);
}
