// a3syn demo -o DIR: the whole method offline (clip proposals + exact ids correspondences) on
// the built-in example quadruped in a built-in scene; ends with the path of report.html.
#include "a3syn/core/errors.h"
#include "a3syn/examples/example_quadruped.h"
#include "a3syn/examples/example_scene.h"
#include "a3syn/pipeline/job.h"
#include "a3syn/pipeline/placement.h"
#include "a3syn/rig/posed_mesh.h"
#include "a3syn/rig/rig_checks.h"
#include "cli_util.h"
#include "placement_flags.h"
#include "pose_backends.h"
#include "pose_options.h"

namespace a3syn::cli {
namespace {

struct DemoArgs {
  std::filesystem::path out = "demo-out";
  std::string scene = "meadow";
  std::string prompt = "a dog lowering its head to graze on the grass";
  PlacementFlags place{.at = {}, .size = {}, .yaw = {}, .default_yaw = 30, .default_at = "0,0,0"};
  PipelineOptions options = pipeline_options();
};

void run_demo(const DemoArgs& a) {
  check_outputs({{"-o", a.out, {}}});
  info("building the example quadruped and the '" + a.scene + "' scene");
  const RiggedAsset rig = make_example_quadruped();
  if (any_failed(check_rig(rig))) throw UnusableRig("the built-in quadruped failed its rig checks");
  const TriangleMesh scene = make_example_scene(a.scene);
  const Vec3 p = placement_location(a.place).value_or(Vec3::Zero());
  const std::vector<Vec3> rest = posed_mesh(rig, rest_state(rig)).vertices;
  const Similarity placement = placement_from_flags(a.place, rest);
  const std::vector<Vec3> placed = placement.apply(rest);
  std::vector<std::string> warnings;
  if (auto w = warn_size_mismatch(placed, scene.vertices)) warnings.push_back(*w);
  JobRequest req;
  req.asset = &rig;
  req.scene = &scene;
  req.placement = placement;
  req.out = a.out;
  req.key = "example-quadruped/" + a.scene;
  req.description.object = "built-in example quadruped";
  req.description.scene = "built-in scene '" + a.scene + "'";
  req.description.prompt = a.prompt;
  req.description.placement = {
      {"from", "flags"},
      {"location", {p.x(), p.y(), p.z()}},
      {"size", a.place.size ? nlohmann::json(*a.place.size) : nlohmann::json()},
      {"yaw_deg", a.place.yaw.value_or(a.place.default_yaw)}};
  req.description.warnings = warnings;
  req.description.backends = {
      {"proposals", "clip"}, {"verifier", "none"}, {"correspondence", "ids"}};
  run_and_report(req, a.options, {}, std::nullopt);
}

}  // namespace

void register_demo(CLI::App& app) {
  auto a = std::make_shared<DemoArgs>();
  auto* cmd = app.add_subcommand(
      "demo", "run the whole method offline on the built-in quadruped in a built-in scene");
  cmd->add_option("-o,--output", a->out, "output directory")->capture_default_str();
  cmd->add_option("--scene", a->scene, "built-in scene: meadow, stairs, box, chair, fence, tree")
      ->capture_default_str();
  cmd->add_option("--prompt", a->prompt, "what the quadruped should be doing")
      ->capture_default_str();
  add_placement_flags(*cmd, a->place, "where it stands");
  add_pipeline_options(*cmd, a->options);
  cmd->callback([a] { run_demo(*a); });
}

}  // namespace a3syn::cli
