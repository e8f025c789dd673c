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
#include "pose_backends.h"
#include "pose_options.h"

namespace a3syn::cli {
namespace {

struct DemoArgs {
  std::filesystem::path out = "demo-out";
  std::string scene = "meadow";
  std::string prompt = "a dog lowering its head to graze on the grass";
  std::string at = "0,0,0";
  double yaw = 30;
  PipelineOptions options;
};

void run_demo(const DemoArgs& a) {
  info("building the example quadruped and the '" + a.scene + "' scene");
  const RiggedAsset rig = make_example_quadruped();
  if (any_failed(check_rig(rig))) throw UnusableRig("the built-in quadruped failed its rig checks");
  const TriangleMesh scene = make_example_scene(a.scene);
  const std::vector<double> p = parse_numbers(a.at, 3, "--at");
  PlacementOptions po;
  po.location = Vec3(p[0], p[1], p[2]);
  po.yaw_deg = a.yaw;
  const Similarity placement = place_object(posed_mesh(rig, rest_state(rig)).vertices, po);
  JobRequest req;
  req.asset = &rig;
  req.scene = &scene;
  req.placement = placement;
  req.out = a.out;
  req.key = "example-quadruped/" + a.scene;
  req.description.object = "built-in example quadruped";
  req.description.scene = "built-in scene '" + a.scene + "'";
  req.description.prompt = a.prompt;
  req.description.placement = {{"from", "flags"}, {"location", p}, {"yaw_deg", a.yaw}};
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
  cmd->add_option("--at", a->at, "X,Y,Z where it stands")->capture_default_str();
  cmd->add_option("--yaw", a->yaw, "turn about +Y in degrees")->capture_default_str();
  add_pipeline_options(*cmd, a->options);
  cmd->callback([a] { run_demo(*a); });
}

}  // namespace a3syn::cli
