#include "pose_options.h"

#include "dof_flags.h"

namespace a3syn::cli {

namespace {

// Image size, sampling, seed and the scene SDF.
void add_view_options(CLI::App& cmd, PipelineOptions& o) {
  cmd.add_option("--image-size", o.image_size, "side of every view in pixels")
      ->capture_default_str()
      ->check(CLI::Range(16, 4096));
  cmd.add_option("--supersample", o.supersample, "RGB supersampling (1-8)")
      ->capture_default_str()
      ->check(CLI::Range(1, 8));
  cmd.add_option("--seed", o.seed, "base seed of proposals and stage-2 view draws")
      ->capture_default_str();
  cmd.add_option("--sdf-resolution", o.sdf.resolution, "scene SDF samples along the grid's side")
      ->capture_default_str()
      ->check(CLI::Range(8, 1024));
}

// Stage 1: proposals, attempts, steps, mask.
void add_stage1_options(CLI::App& cmd, PipelineOptions& o) {
  const auto pos = CLI::PositiveNumber;
  const auto nonneg = CLI::NonNegativeNumber;
  cmd.add_option("--proposals-per-attempt", o.stage1.proposals,
                 "stage 1: proposals (seeds) per attempt")
      ->capture_default_str()
      ->check(pos);
  cmd.add_option("--max-attempts", o.stage1.max_attempts,
                 "stage 1: proposal attempts before the verifier's no is final")
      ->capture_default_str()
      ->check(pos);
  cmd.add_option("--stage1-steps", o.stage1.steps, "stage 1: Adam steps")
      ->capture_default_str()
      ->check(nonneg);
  cmd.add_option("--dilate", o.stage1.dilation, "repaint mask dilation, fraction of the image side")
      ->capture_default_str()
      ->check(nonneg);
}

// Stage 2: rounds, views, steps, denoising, epsilon, attempts.
void add_stage2_options(CLI::App& cmd, PipelineOptions& o) {
  const auto pos = CLI::PositiveNumber;
  const auto nonneg = CLI::NonNegativeNumber;
  cmd.add_option("--rounds", o.stage2.rounds, "stage 2: rounds")
      ->capture_default_str()
      ->check(nonneg);
  cmd.add_option("--stage2-views", o.stage2.views, "stage 2: views per round (4 tile 2x2)")
      ->capture_default_str()
      ->check(pos);
  cmd.add_option("--stage2-steps", o.stage2.steps, "stage 2: Adam steps per round")
      ->capture_default_str()
      ->check(nonneg);
  cmd.add_option("--gamma-start", o.stage2.gamma_start,
                 "stage 2: denoise strength of the first round")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  cmd.add_option("--gamma-end", o.stage2.gamma_end, "stage 2: denoise strength of the last round")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  cmd.add_option("--epsilon", o.stage2.epsilon,
                 "stage 2: view loss threshold, pixels^2 at --epsilon-size")
      ->capture_default_str()
      ->check(pos);
  cmd.add_option("--epsilon-size", o.stage2.epsilon_image_size,
                 "image side epsilon is stated for (scaled by the square)")
      ->capture_default_str()
      ->check(pos);
  cmd.add_option("--stage2-attempts", o.stage2.max_attempts,
                 "stage 2: proposals per round while no view passes epsilon")
      ->capture_default_str()
      ->check(pos);
}

// Settling, the loss weights and the contact rule.
void add_loss_options(CLI::App& cmd, PipelineOptions& o) {
  const auto nonneg = CLI::NonNegativeNumber;
  cmd.add_flag(
      "!--no-settle", o.settle_contact,
      "keep the optimiser's last pose even when it hovers above contact (the paper's output)");
  cmd.add_option("--lambda-tp", o.fit.loss.lambda_tp, "bone-translation penalty weight")
      ->capture_default_str()
      ->check(nonneg);
  cmd.add_option("--lambda-seam", o.fit.loss.lambda_seam,
                 "seam term weight (keeps translated parts attached)")
      ->capture_default_str()
      ->check(nonneg);
  cmd.add_option_function<std::string>(
         "--contact-pull",
         [&o](const std::string& rule) { o.contact.rule = contact_pull_from_name(rule); },
         "when the SDF term pulls towards contact: always (the paper), touching (stage 2, "
         "when the pose lies within --contact-margin of the scene), never")
      ->check(CLI::IsMember({"always", "touching", "never"}));
  cmd.add_option("--contact-margin", o.contact.margin,
                 "touching: lowest-vertex gap counted as contact, in body lengths")
      ->capture_default_str()
      ->check(nonneg);
  cmd.add_option("--lambda-rp", o.fit.loss.lambda_rp, "rotation penalty weight")
      ->capture_default_str()
      ->check(nonneg);
  cmd.add_option("--lambda-pen", o.fit.loss.sdf.lambda_penetration, "penetration weight")
      ->capture_default_str()
      ->check(nonneg);
  cmd.add_option("--lambda-contact", o.fit.loss.sdf.lambda_contact, "contact weight")
      ->capture_default_str()
      ->check(nonneg);
}

// The guards against fits that wrong matches pull off (docs/presets.md).
void add_guard_options(CLI::App& cmd, PipelineOptions& o) {
  const auto nonneg = CLI::NonNegativeNumber;
  cmd.add_option("--trim-factor", o.trim.factor,
                 "after a stage's fit, bones left farther from their targets than this many "
                 "times the view's median bone (and --trim-min-residual) are taken out and the "
                 "stage fits again; 0 = off (the paper)")
      ->capture_default_str()
      ->check(nonneg);
  cmd.add_option("--trim-min-residual", o.trim.min_residual,
                 "bone trimming: residuals below this many pixels (at --epsilon-size) are kept")
      ->capture_default_str()
      ->check(nonneg);
  cmd.add_option("--refuse-ratio", o.refuse_ratio,
                 "a stage whose fit ends with L_BC above this many epsilons keeps the pose it "
                 "started from; 0 = off (the paper)")
      ->capture_default_str()
      ->check(nonneg);
  cmd.add_option("--stage1-rematch", o.stage1.rematch,
                 "stage 1: steps in this many blocks, each matching the proposal again from the "
                 "pose reached; 1 = one match (the paper)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd.add_option("--stage1-candidates", o.stage1.candidates,
                 "stage 1: fit up to this many accepted proposals and keep the one whose fit "
                 "ends with the lowest L_BC; 1 = the first accepted (the paper)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd.add_option("--stage2-rematch", o.stage2.rematch,
                 "stage 2: per round, steps in this many blocks, each matching the round's "
                 "proposal again and filtering by epsilon at the pose reached; 1 = the paper")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd.add_option("--tau", o.correspondence.tau,
                 "matches whose score (a feature match's cosine) is below this are dropped")
      ->capture_default_str()
      ->check(CLI::Range(-1.0, 1.0));
  BoneVerificationOptions& v = o.correspondence.verify;
  cmd.add_option("--verify-px", v.inlier_px,
                 "geometric verification: per bone, keep only the matches a 2D similarity from "
                 "our render to the proposal maps within this many pixels (RANSAC), and drop "
                 "bones whose matches agree on none; 0 = off (the paper; docs/features.md)")
      ->capture_default_str()
      ->check(nonneg);
  cmd.add_option("--verify-min-fraction", v.min_fraction,
                 "geometric verification: a bone needs at least this fraction of its matches "
                 "as inliers")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  cmd.add_option("--verify-min-inliers", v.min_inliers,
                 "geometric verification: a bone needs at least this many inliers")
      ->capture_default_str()
      ->check(CLI::Range(2, 1000000));
  cmd.add_option("--verify-joint-px", v.joint_px,
                 "geometric verification, joint check: a bone and its parent are joined when "
                 "their similarities put the bone's joint within this many pixels; only the "
                 "largest joined set of bones is kept; 0 = off (needs --verify-px)")
      ->capture_default_str()
      ->check(nonneg);
}

}  // namespace

void add_pipeline_options(CLI::App& cmd, PipelineOptions& o) {
  // First: CLI11 runs the callbacks in the order the options were added, so the preset sets
  // its fields and any later flag (--contact-pull, ...) overrides one of them.
  cmd.add_option_function<std::string>(
         "--preset", [&o](const std::string& name) { apply_preset(preset_from_name(name), o); },
         "robust (the default: the benchmark's choice, docs/presets.md), paper (every value "
         "as the paper states it, and the SDF always pulling to contact) or features (robust "
         "with the guards that matches from images need: trimming, refusal, re-matching, "
         "verification, epsilon 3000); single-value flags override it")
      ->check(CLI::IsMember({"paper", "robust", "features"}))
      ->default_str(std::string(preset_name(o.preset)));
  add_dof_flags(&cmd, o.dof);
  add_view_options(cmd, o);
  add_stage1_options(cmd, o);
  add_stage2_options(cmd, o);
  add_loss_options(cmd, o);
  add_guard_options(cmd, o);
}

}  // namespace a3syn::cli
