// a3syn pose: the whole method on a rigged object in a scene, from a prompt (DESIGN.md 2).
//   a3syn pose --object ASSET --scene SCENE --prompt TEXT --at X,Y,Z [--size M] [--yaw DEG] -o DIR
//   a3syn pose --case cases.json --root ../shared --id ID -o DIR
#include <memory>

#include "a3syn/asset/load.h"
#include "a3syn/core/errors.h"
#include "a3syn/pipeline/job.h"
#include "a3syn/pipeline/placement.h"
#include "a3syn/rig/posed_mesh.h"
#include "a3syn/rig/rig_checks.h"
#include "a3syn/scene/scene_mesh.h"
#include "backend_options.h"
#include "cli_util.h"
#include "load_object.h"
#include "matching_flags.h"
#include "placement_flags.h"
#include "pose_backends.h"
#include "pose_options.h"

namespace a3syn::cli {
namespace {

struct PoseArgs {
  std::string object, scene, prompt, cases, root, id;
  PlacementFlags place;
  std::filesystem::path out;
  std::vector<std::string> proposals;  //!< NAME, or images DIR
  bool correspondence_given = false;
  bool resume = false;
  BackendChoice backends;
  MatchingFlags matching;  //!< resolved against the preset into backends.matching
  PipelineOptions options = pipeline_options();
};

//! Object, scene, prompt and placement from the flags or the cases file (never its target).
struct Inputs {
  std::filesystem::path object, scene;
  std::string prompt, case_id;
  Vec3 location = Vec3::Zero();
  std::optional<Similarity> initial;  //!< the case's drop
  std::optional<CaseTarget> target;   //!< only for --proposals oracle
};

Inputs gather(const PoseArgs& a) {
  Inputs in;
  if (!a.cases.empty()) {
    if (a.id.empty()) throw InvalidInput("--case needs --id");
    if (a.root.empty())
      throw InvalidInput("--case needs --root (the folder its paths are relative to)");
    const CaseInputs c = read_case(a.cases, a.root, a.id);
    in.object = c.object;
    in.scene = c.scene;
    in.prompt = c.prompt;
    in.location = c.location;
    in.initial = c.initial;
    in.case_id = c.id;
    if (a.backends.proposals == "oracle") in.target = read_case_target(a.cases, a.id);
  }
  if (!a.object.empty()) in.object = a.object;
  if (!a.scene.empty()) in.scene = a.scene;
  if (!a.prompt.empty()) in.prompt = a.prompt;
  if (const std::optional<Vec3> at = placement_location(a.place)) {
    in.location = *at;
    in.initial.reset();
  }
  if (in.object.empty())
    throw InvalidInput("pose needs --object ASSET (or --case FILE --root DIR --id ID)");
  if (in.scene.empty()) throw InvalidInput("pose needs --scene SCENE");
  if (in.prompt.empty()) throw InvalidInput("pose needs --prompt TEXT");
  return in;
}

//! --proposals NAME [DIR] into the choice; without --correspondence, sources that give images
//! only (images, model backends) are matched by the weight-free `classical` extractor.
void resolve_backends(PoseArgs& a) {
  if (!a.proposals.empty()) a.backends.proposals = a.proposals[0];
  if (a.backends.proposals == "images") {
    if (a.proposals.size() < 2)
      throw InvalidInput(
          "--proposals images needs the folder of the images: --proposals images DIR");
    a.backends.images_dir = a.proposals[1];
  } else if (a.proposals.size() > 1) {
    throw InvalidInput("--proposals " + a.proposals[0] + " takes no folder (only images DIR does)");
  }
  const bool renders = a.backends.proposals == "clip" || a.backends.proposals == "oracle";
  if (!a.correspondence_given && !renders) a.backends.correspondence = "classical";
}

void run_pose(PoseArgs& a) {
  resolve_backends(a);
  a.backends.matching = matching_options(a.matching, a.options.preset);
  if (a.backends.correspondence != "ids" && a.options.preset != Preset::features)
    info(
        "a3syn: note: --preset features carries the guards that feature matches need "
        "(docs/presets.md has what they gain on the cases benchmark)");
  Inputs in = gather(a);
  check_outputs({{"-o", a.out, {}}}, {in.object, in.scene});
  if (a.cases.empty() && a.place.at.empty())
    throw InvalidInput("pose needs --at X,Y,Z (where the object stands in the scene)");
  info("loading " + in.object.string() + " and " + in.scene.string());
  const RiggedAsset asset = load_asset_logged(in.object);
  if (asset.skins.empty())
    throw UnusableRig(in.object.string() + ": the asset has no skin, nothing to pose");
  if (any_failed(check_rig(asset)))
    throw UnusableRig(in.object.string() + ": rig checks failed (see a3syn check)");
  std::vector<std::string> warnings;
  const TriangleMesh scene = load_scene_mesh(in.scene, &warnings);
  const TriangleMesh rest = posed_mesh(asset, rest_state(asset));
  Similarity placement;
  nlohmann::json pj;
  if (in.initial && !a.place.given()) {
    placement = *in.initial;
    pj = {{"from", "case"}, {"location", {in.location.x(), in.location.y(), in.location.z()}}};
  } else {
    placement = placement_from_flags(a.place, rest.vertices, in.location);
    pj = {{"from", "flags"},
          {"location", {in.location.x(), in.location.y(), in.location.z()}},
          {"size", a.place.size ? nlohmann::json(*a.place.size) : nlohmann::json()},
          {"yaw_deg", a.place.yaw.value_or(a.place.default_yaw)}};
  }
  pj["translation"] = {placement.translation.x(), placement.translation.y(),
                       placement.translation.z()};
  pj["rotation"] = {placement.rotation.x(), placement.rotation.y(), placement.rotation.z()};
  pj["scale"] = placement.scale();
  const std::vector<Vec3> placed = placement.apply(rest.vertices);
  const PlacementCheck pc =
      check_placement(placed, scene, in.location, a.cases.empty() ? "--at" : "the case's location");
  for (const std::string& w : pc.warnings) {
    info("a3syn: warning: " + w);
    warnings.push_back(w);
  }
  JobRequest req;
  req.asset = &asset;
  req.scene = &scene;
  req.placement = placement;
  req.out = a.out;
  req.key = file_hash(in.object) + file_hash(in.scene);
  req.resume = a.resume;
  req.description.object = in.object.string();
  req.description.scene = in.scene.string();
  req.description.prompt = in.prompt;
  req.description.case_id = in.case_id;
  req.description.placement = pj;
  req.description.warnings = warnings;
  req.description.backends = {{"proposals", a.backends.proposals},
                              {"verifier", a.backends.verifier},
                              {"correspondence", a.backends.correspondence}};
  if (!a.backends.images_dir.empty())
    req.description.backends["images"] = a.backends.images_dir.string();
  run_and_report(req, a.options, a.backends, in.target);
}

}  // namespace

void register_pose(CLI::App& app) {
  auto a = std::make_shared<PoseArgs>();
  CLI::App* cmd = app.add_subcommand(
      "pose", "pose a rigged object in a scene from a text prompt (the whole method)");
  cmd->add_option("--object", a->object, "rigged object (glTF/GLB, FBX, ...)");
  cmd->add_option("--scene", a->scene, "scene mesh file");
  cmd->add_option("--prompt", a->prompt, "what the object should be doing");
  add_placement_flags(*cmd, a->place, "where the object stands in the scene (bottom centre)");
  cmd->add_option("--case", a->cases,
                  "benchmark cases file (a3syn-cases/1): object, scene, prompt, placement");
  cmd->add_option("--root", a->root, "folder the case paths are relative to");
  cmd->add_option("--id", a->id, "case id");
  cmd->add_option("-o,--output", a->out, "output directory")->required();
  cmd->add_option("--proposals", a->proposals,
                  "proposal source: clip, oracle (needs --case), images DIR (your own images, "
                  "docs/features.md) or a model backend")
      ->expected(1, 2)
      ->default_str("clip");
  cmd->add_option("--verifier", a->backends.verifier, "proposal verifier: none or a model backend")
      ->capture_default_str();
  CLI::Option* corr = cmd->add_option(
      "--correspondence", a->backends.correspondence,
      "correspondence: ids (exact; clip and oracle), classical (weight-free features; the "
      "default for images and model backends) or torchscript (--feature-model, e.g. DINOv2)");
  corr->default_str("ids");
  cmd->add_flag("--resume", a->resume,
                "go on with the interrupted run beside -o (e.g. once the images that "
                "--proposals images waited for are there); an error when there is none");
  // Endpoints, --config, --cache (default: in the output directory) and the rest.
  add_backend_options(*cmd, a->backends.config);
  add_pipeline_options(*cmd, a->options);
  add_matching_flags(*cmd, a->matching);
  cmd->callback([a, corr] {
    a->correspondence_given = corr->count() > 0;
    run_pose(*a);
  });
}

}  // namespace a3syn::cli
