#pragma once
// The method end to end (DESIGN.md 2): the rest-pose object placed in the scene, the scene SDF
// around it, stage 1 (one view: view choice, dilated mask, N proposals, verification with a
// retry limit, correspondence, 200 Adam steps) and stage 2 (3 rounds of 4 views tiled 2x2,
// partial denoising gamma 0.8 -> 0.6, per-view correspondence, the epsilon view filter, 100
// steps per round). Every number is an option whose default is the paper's (DESIGN.md 5).
// Model calls go through a ProposalSource, a Correspondence and an optional Verifier; stage
// results go to a StageStore so an interrupted run resumes from its last finished stage.
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "a3syn/corr/bone_correspondence.h"
#include "a3syn/optim/bone_trim.h"
#include "a3syn/optim/fit.h"
#include "a3syn/optim/presets.h"
#include "a3syn/pipeline/correspondence.h"
#include "a3syn/pipeline/model_backends.h"
#include "a3syn/pipeline/proposal_source.h"
#include "a3syn/render/camera_ring.h"
#include "a3syn/render/view_selection.h"
#include "a3syn/rig/degrees_of_freedom.h"
#include "a3syn/scene/metrics.h"
#include "a3syn/scene/scene_sdf.h"

namespace a3syn {

struct Stage1Config {
  //! Proposals per attempt, seeds seed + attempt * N + i. DESIGN.md names "N seeds" without
  //! a number; 4 is what one batch of a diffusion server returns cheaply.
  int proposals = 4;
  int max_attempts = 3;  //!< rounds of N proposals before the verifier's "no" is final
  int steps = 200;
  double dilation = 0.15;  //!< repaint mask dilation radius, fraction of the image side
  Stage1Options view;
  //! Not in the paper (it only rotates): bone translations move in stage 1 too. Off by
  //! default: one view cannot tell a foot translated in depth from a leg turned, and the
  //! fit then explains the view with translations that stage 2's views reject
  //! (docs/benchmark.md); they start in stage 2, where several views pin them down.
  bool translate = false;
  //! Keep the object's depth along the stage-1 camera's axis (optim/presets.h
  //! stage1_fixed_depth: the robust preset; the paper lets it move).
  bool fixed_depth = false;
  //! Ours (1 = the paper: one match, then every step): the steps run in this many blocks and
  //! each block after the first matches the accepted proposal again from the pose reached.
  //! Image features match far better across a small pose change than a large one
  //! (docs/features.md), so the targets improve as the pose approaches the proposal's.
  int rematch = 1;
  //! Ours (1 = the paper: the first proposal the verifier accepts): up to this many accepted
  //! proposals are fitted, each from the same start with its own re-match blocks, and the
  //! one whose fit ends with the lowest L_BC is kept. The idea: wrong matches leave targets
  //! no pose explains. On the classical benchmark it did not lower the mean, so no preset
  //! sets it (docs/benchmark.md, "Several stage-1 candidates"). A source that makes no
  //! images on its own (ProposalSource::makes_more) gives one.
  int candidates = 1;
};

struct Stage2Config {
  int rounds = 3;
  int views = 4;  //!< tiled 2x2
  double gamma_start = 0.8;
  double gamma_end = 0.6;
  int steps = 100;
  //! epsilon in pixels^2 for views of epsilon_image_size pixels (the paper's 2x2 tile of a
  //! 1024 px image); scaled with the square of the size actually used.
  double epsilon = 1000.0;
  int epsilon_image_size = 512;
  double keep_ratio = 0.0;  //!< optim/view_filter.h; 0 = the paper's rule
  int max_attempts = 3;     //!< proposals per round while no view passes epsilon
  double dilation = 0.15;
  //! As Stage1Config::rematch, per round: after each block the round's views are matched
  //! against the same proposal again and filtered by epsilon at the pose reached.
  int rematch = 1;
  //! Rounds from this one on (1-based) match their first proposal as a re-match block does
  //! (CorrespondenceInput::rematch: a guided search, FeatureMatchOptions::rematch_search_px):
  //! the pose they start from is the previous round's fit to the same prompt, so the proposal
  //! lies near it. 0 = never (the paper).
  int guided_from_round = 0;
};

//! What the SDF term's pull to contact (optim/losses.h: min_v psi while no vertex penetrates)
//! does; the push-out is on in every rule.
enum class ContactPull {
  always,    //!< the paper: every fit pulls towards contact
  touching,  //!< pull only where the evidence puts the object on the scene (ContactPullOptions)
  never,     //!< never pull; contact comes from settling alone
};

struct ContactPullOptions {
  ContactPull rule = ContactPull::always;
  //! touching: stage 1 never pulls (one view trades depth for contact); a stage-2 round pulls
  //! when the pose it starts from has its lowest vertex within margin body lengths (the
  //! placed rest pose's longest box side at the current scale) of the scene. A pose the views
  //! put higher stays where they put it.
  double margin = 0.05;
};

//! "always", "touching" or "never"; InvalidInput naming the word otherwise.
ContactPull contact_pull_from_name(const std::string& name);
std::string contact_pull_name(ContactPull rule);

struct PipelineOptions {
  //! The preset the preset-governed fields were last set from (pipeline_presets.h
  //! apply_preset); a label for result.json and the benchmark, which also record every value.
  Preset preset = Preset::paper;
  int image_size = 512;  //!< side of every view
  int supersample = 1;   //!< RGB renders (2 looks smoother and costs 4x the shading)
  RingOptions ring;      //!< elevations, azimuths, field of view (size set from image_size)
  //! The ring's visibility statistics are counted at this side: the view choice compares
  //! pixel fractions, which a small image measures as well as a large one.
  int stats_size = 128;
  SdfOptions sdf;           //!< resolution; the grid is a cube around the object
  double sdf_extent = 2.0;  //!< the SDF cube's half side in object bounding radii
  Stage1Config stage1;
  Stage2Config stage2;
  FitOptions fit;              //!< learning rates and loss weights (steps come from the stages)
  ContactPullOptions contact;  //!< when fit.loss.sdf.lambda_contact applies
  //! Which bones also translate (rig/degrees_of_freedom.h); translate = false is the paper.
  DegreesOfFreedomOptions dof;
  BoneCorrespondenceOptions correspondence;
  //! Bones a stage's fit leaves far from their targets are taken out and the stage fits again
  //! (optim/bone_trim.h; min_residual in pixels at stage2.epsilon_image_size, scaled with the
  //! view side). factor 0 = off, the paper.
  BoneTrimOptions trim;
  //! A stage whose fit ends with L_(MV)BC above refuse_ratio * epsilon keeps the pose it
  //! started from (the paper takes every fit). 0 = off.
  double refuse_ratio = 0.0;
  MetricOptions metrics;
  std::uint64_t seed = 0;
  //! Not in the paper: Adam's last steps leave an object pulled to contact hovering a little
  //! above it (min psi of a few millimetres, so contact reads 0). When every vertex is
  //! outside and the gap is below settle_limit bounding radii, the object is dropped along -Y
  //! until its lowest vertex touches (settle_depth radii deep), and kept there only while
  //! non-collision stays >= 0.99. false = the paper's output.
  bool settle_contact = true;
  double settle_limit = 0.05;
  double settle_depth = 1e-3;
};

//! Stage 2's epsilon for views of image_size pixels.
double scaled_epsilon(const Stage2Config& stage2, int image_size);

//! Denoise strength of stage-2 round r (linear from gamma_start to gamma_end).
double round_gamma(const Stage2Config& stage2, int round);

//! The object placed at rest in the scene with the scene's SDF around it.
struct PreparedScene {
  const RiggedAsset* asset = nullptr;
  const TriangleMesh* scene = nullptr;
  Similarity placement;
  TriangleMesh rest;  //!< the placed rest-pose object
  SceneSdf sdf;
  double seconds = 0;  //!< wall time of the SDF
};

//! Keeps pointers: asset and scene must outlive the result.
PreparedScene prepare_scene(const RiggedAsset& asset, const TriangleMesh& scene,
                            const Similarity& placement, const PipelineOptions& options = {});

//! Where stage results and images go; an implementation keeps them across interrupted runs.
class StageStore {
 public:
  virtual ~StageStore() = default;
  //! The record saved under name, when there is one for the same inputs.
  virtual std::optional<nlohmann::json> load(const std::string& name) = 0;
  virtual void save(const std::string& name, const nlohmann::json& record) = 0;
  //! Writes an image at a path relative to the output (views/...).
  virtual void write_image(const std::string& relative, const Image& image) = 0;
};

struct PipelineServices {
  ProposalSource* source = nullptr;          //!< required
  Correspondence* correspondence = nullptr;  //!< required
  Verifier* verifier = nullptr;              //!< null: every proposal is accepted
  StageStore* store = nullptr;               //!< null: nothing saved or resumed
  //! level 0: one line per stage and round; 1: details.
  std::function<void(int level, const std::string& line)> log;
  nlohmann::json description;  //!< the services and their settings, for result.json
  ClipScorer* clip = nullptr;  //!< null: no CLIP score (pipeline/clip_score.h)
};

struct PipelineResult {
  FitParameters parameters;
  //! parameters in the rig's terms (optim/fit_pose.h to_pose): node rotations, node
  //! translations in the parent's frame (empty without translated bones), the similarity
  Pose pose;
  std::vector<int> translated_nodes;  //!< nodes with a translation, in FitParameters::D order
  LossTerms terms;                    //!< final losses of the last fit
  std::vector<StepRecord> log;        //!< every step, stage 2 rounds after stage 1 (steps continue)
  PhysicalMetrics metrics;
  std::vector<nlohmann::json> stages;  //!< the stage records (stage1, stage2_round1, ...)
  nlohmann::json proposal;             //!< info of the accepted stage-1 proposal
  nlohmann::json settle;               //!< what settle_contact did
  nlohmann::json clip_score;           //!< pipeline/clip_score.h; null without a ClipScorer
  std::vector<std::string> warnings;
  //! Why the run is a failure (pipeline/result_check.h, filled by run_job); empty: a result.
  std::vector<std::string> problems;
  double seconds_total = 0;
  //! Wall times by stage ("stage1", "stage1_proposals", "stage2_round1", ..., "pipeline");
  //! kept out of the stage records so a replayed run's records are the same bytes.
  std::map<std::string, double> seconds;
};

//! InvalidInput for options out of range; SolverError when the verifier rejected every
//! proposal up to the limit; BackendError from the services.
PipelineResult run_pipeline(const PreparedScene& job, const std::string& prompt,
                            const PipelineServices& services, const PipelineOptions& options = {});

//! Options as JSON for result.json and the resume key.
nlohmann::json options_json(const PipelineOptions& options);

}  // namespace a3syn
