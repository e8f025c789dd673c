#include "a3syn/pipeline/pipeline.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>

#include "a3syn/core/bounding_box.h"
#include "a3syn/core/errors.h"
#include "a3syn/core/format.h"
#include "a3syn/optim/bone_trim.h"
#include "a3syn/optim/fit_pose.h"
#include "a3syn/optim/view_filter.h"
#include "a3syn/pipeline/overlay.h"
#include "a3syn/pipeline/records.h"
#include "a3syn/pipeline/view_render.h"
#include "a3syn/render/mask.h"
#include "a3syn/render/ring_choice.h"
#include "a3syn/rig/posed_asset.h"
#include "a3syn/rig/posed_mesh.h"
#include "a3syn/scene/scene_sdf_field.h"

namespace a3syn {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

//! Everything one run shares: the model, the scene field, the current parameters.
struct Run {
  const PreparedScene& job;
  const std::string& prompt;
  const PipelineServices& svc;
  const PipelineOptions& o;
  Articulation model;
  SceneSdfField field;
  TriangleMesh object;  //!< template: triangles, uvs, materials; vertices replaced per pose
  RingOptions ring, stats_ring;
  FitParameters params;
  PipelineResult result;
  int step_offset = 0;

  Run(const PreparedScene& j, const std::string& p, const PipelineServices& s,
      const PipelineOptions& opt)
      : job(j),
        prompt(p),
        svc(s),
        o(opt),
        model(*j.asset, rest_state(*j.asset), degrees_of_freedom(*j.asset, opt.dof)),
        field(j.sdf) {
    object = posed_triangle_mesh(*j.asset, model.skinning(), model.positions());
    ring = o.ring;
    ring.width = ring.height = o.image_size;
    stats_ring = ring;
    stats_ring.width = stats_ring.height = std::min(o.stats_size, o.image_size);
    params = rest_parameters(model, j.placement);
  }

  void log(int level, const std::string& line) const {
    if (svc.log) svc.log(level, line);
  }
  void image(const std::string& rel, const Image& img) const {
    if (svc.store) svc.store->write_image(rel, img);
  }
  const TriangleMesh& posed(const FitParameters& p) {
    ChainState st;
    chain_forward_matrices(model, p, st);
    chain_forward_vertices(model, st);
    object.vertices = std::move(st.y);
    return object;
  }
  //! The fit of one stage from the current parameters; with PipelineOptions::trim, the bones
  //! it left far from their targets are taken out and the stage fits again (noted in record).
  FitResult optimise(const std::vector<FitView>& views, int steps, bool translate, bool pull,
                     nlohmann::json& record, const Vec3& fixed_direction = Vec3::Zero()) {
    FitOptions f = o.fit;
    f.steps = steps;
    if (!translate) f.learning_rates.bone_translation = 0.0;
    if (!pull) f.loss.sdf.lambda_contact = 0.0;
    f.fixed_translation_direction = fixed_direction;
    FitResult r = fit(model, views, &field, params, f);
    if (o.trim.factor <= 0) return r;
    BoneTrimOptions t = o.trim;
    t.min_residual *= static_cast<double>(o.image_size) / o.stage2.epsilon_image_size;
    const BoneTrimResult trimmed = trim_bones(views, bone_residuals(model, views, r.parameters), t);
    if (trimmed.trimmed == 0) return r;
    record["trimmed"] = trimmed.note;
    record["untrimmed_bc"] = r.terms.bc;
    log(1, "bones " + trimmed.note + "; fitting again");
    return fit(model, trimmed.views, &field, params, f);
  }
  //! PipelineOptions::refuse_ratio: a fit that ends with L_(MV)BC above refuse_ratio * epsilon
  //! explains its own views no better than a wrong pose would, so the stage keeps the pose it
  //! started from. Returns whether r is refused (and notes it in record).
  bool refuse(const FitResult& r, nlohmann::json& record) {
    const double limit = o.refuse_ratio * scaled_epsilon(o.stage2, o.image_size);
    if (o.refuse_ratio <= 0 || !(r.terms.bc > limit)) return false;
    record["refused"] =
        format("the fit ended with L_BC %.0f px^2, above %.0f px^2; the pose is kept as it was",
               r.terms.bc, limit);
    log(0, "  refused: " + record["refused"].get<std::string>());
    return true;
  }
  //! The current pose's lowest vertex above the scene (psi, metres; negative inside).
  double lowest_gap() {
    double m = std::numeric_limits<double>::infinity();
    for (const Vec3& x : posed(params).vertices) m = std::min(m, job.sdf.sample(x));
    return m;
  }
  //! The placed rest pose's longest box side at the current scale.
  double body_length() const {
    return bounding_box(job.rest.vertices).longest_side() *
           std::exp(params.T.log_scale - job.placement.log_scale);
  }
  //! Whether the next fit pulls to contact (ContactPullOptions), noted in its stage record.
  bool pull_contact(bool stage1, nlohmann::json& record) {
    bool pull = o.contact.rule == ContactPull::always;
    if (o.contact.rule == ContactPull::touching && !stage1) {
      const double gap = lowest_gap(), length = body_length();
      pull = gap <= o.contact.margin * length;
      record["contact_gap_body_lengths"] = gap / length;
    }
    record["contact_pull"] = pull;
    return pull;
  }
  void take(const FitResult& r, nlohmann::json& record) {
    params = r.parameters;
    result.terms = r.terms;
    for (StepRecord s : r.log) {
      s.step += step_offset;
      result.log.push_back(std::move(s));
    }
    step_offset += r.steps_done;
    record["parameters"] = to_json(r.parameters);
    record["terms"] = to_json(r.terms);
    record["log"] = to_json(r.log);
    record["steps_done"] = r.steps_done;
    if (!r.message.empty()) record["fit_message"] = r.message;
  }
  //! What take() changes, so that a fit can be tried and undone (stage-1 candidates).
  struct FitState {
    FitParameters params;
    LossTerms terms;
    std::vector<StepRecord> log;
    int step_offset = 0;
  };
  FitState fit_state() const { return {params, result.terms, result.log, step_offset}; }
  void restore(FitState s) {
    params = std::move(s.params);
    result.terms = s.terms;
    result.log = std::move(s.log);
    step_offset = s.step_offset;
  }
  //! The pose as it is, recorded as the stage's result (a stage that kept no fit).
  void keep_pose(nlohmann::json& record) {
    FitResult same;
    same.parameters = params;
    same.terms = result.terms;
    take(same, record);
  }
  //! One block of a stage's steps: fits into r, notes in the stage record what trimming did,
  //! and takes r unless refuse() turns it down (then the block is noted). Returns whether taken.
  bool fit_block(const std::vector<FitView>& views, int steps, bool translate, bool pull, int block,
                 nlohmann::json& record, FitResult& r, const Vec3& fixed_direction = Vec3::Zero()) {
    nlohmann::json block_record;
    r = optimise(views, steps, translate, pull, block_record, fixed_direction);
    for (const char* k : {"trimmed", "untrimmed_bc"})
      if (block_record.contains(k)) record[k] = block_record[k];
    if (refuse(r, record)) {
      record["refused_terms"] = to_json(r.terms);
      record["refused_block"] = block;
      return false;
    }
    take(r, record);
    return true;
  }
  //! A stage's steps in `blocks` blocks (the stage config's rematch; 1 is the paper's single
  //! match). Before each block after the first, rematch(block, rematched) matches again at the
  //! pose reached, appends its record and returns the views to fit (none: stop). views ends as
  //! the last views fitted; with no block taken the stage keeps the pose it started from.
  FitResult fit_blocks(int blocks, int steps, std::vector<FitView>& views, bool translate,
                       bool pull, nlohmann::json& record,
                       const std::function<std::vector<FitView>(int, nlohmann::json&)>& rematch,
                       const Vec3& fixed_direction = Vec3::Zero()) {
    blocks = std::max(1, blocks);
    nlohmann::json rematched = nlohmann::json::array();
    FitResult r;
    // The stage record holds every taken block's steps (numbered within the stage), so a
    // resumed run restores the same log as the run that saved it.
    std::vector<StepRecord> stage_log;
    int stage_steps = 0;
    bool taken = false;
    for (int b = 0; b < blocks; ++b) {
      if (b > 0) {
        std::vector<FitView> again = rematch(b, rematched);
        if (again.empty()) break;
        views = std::move(again);
      }
      if (!fit_block(views, steps * (b + 1) / blocks - steps * b / blocks, translate, pull, b,
                     record, r, fixed_direction))
        break;
      for (StepRecord s : r.log) {
        s.step += stage_steps;
        stage_log.push_back(std::move(s));
      }
      stage_steps += r.steps_done;
      taken = true;
    }
    if (taken) {
      record["log"] = to_json(stage_log);
      record["steps_done"] = stage_steps;
    } else {
      keep_pose(record);
    }
    if (blocks > 1) record["rematch"] = rematched;
    return r;
  }
  //! Restores a saved stage; false when there is none.
  bool resume(const std::string& name) {
    if (!svc.store) return false;
    const std::optional<nlohmann::json> rec = svc.store->load(name);
    if (!rec) return false;
    FitResult r;
    r.parameters = parameters_from_json(rec->at("parameters"), name);
    r.terms = terms_from_json(rec->at("terms"));
    r.log = log_from_json(rec->at("log"), name);
    r.steps_done = rec->value("steps_done", 0);
    nlohmann::json copy = *rec;
    take(r, copy);
    copy["resumed"] = true;
    result.stages.push_back(copy);
    log(0, name + ": resumed from the saved stage result");
    return true;
  }
  void finish(const std::string& name, nlohmann::json& record) {
    record["name"] = name;
    if (svc.store) svc.store->save(name, record);
    result.stages.push_back(record);
  }
  //! Correspondence of one view -> its bone clusters (empty when nothing matched).
  CorrespondenceInput input_of(const ProposalView& view, const ViewRender& ours,
                               const Image& proposal, const VertexPixels* exact,
                               int rematch) const {
    CorrespondenceInput in;
    in.rematch = rematch;
    in.camera = &view.camera;
    in.render = &view.render;
    in.proposal = &proposal;
    in.render_pixels = &ours.pixels;
    in.render_visible = &ours.layers.vertex_visible;
    in.proposal_vertices = exact;
    in.region = &view.mask;
    in.vertex_bone = &model.vertex_bone();
    return in;
  }
  std::vector<BoneCluster> clusters(const ProposalView& view, const ViewRender& ours,
                                    const Image& proposal, const VertexPixels* exact,
                                    nlohmann::json& info, int rematch = 0) {
    const BoneJoints2D skeleton = joints_in(view.camera);
    CorrespondenceInput in = input_of(view, ours, proposal, exact, rematch);
    in.skeleton = skeleton.joint.empty() ? nullptr : &skeleton;
    return clusters_of(svc.correspondence->match(in), ours, in.skeleton, info);
  }
  //! The skeleton of the current pose as camera sees it. Every correspondence gets it (the
  //! bone joint check and a matcher's kinematic repair read it; projecting the joints costs
  //! little beside a match).
  BoneJoints2D joints_in(const Camera& camera) const {
    BoneJoints2D k;
    const std::vector<int>& node_parent = model.parent();
    for (int b = 0; b < model.bone_count(); ++b) {
      int n = node_parent[static_cast<std::size_t>(model.bone_node()[static_cast<std::size_t>(b)])];
      while (n >= 0 && model.node_bone()[static_cast<std::size_t>(n)] < 0)
        n = node_parent[static_cast<std::size_t>(n)];
      k.parent.push_back(n >= 0 ? model.node_bone()[static_cast<std::size_t>(n)] : -1);
    }
    ChainState st;
    chain_forward_matrices(model, params, st);
    for (const Vec3& j : bone_positions(model, st)) k.joint.push_back(project(camera, j));
    return k;
  }
  //! One view's matches -> its bone clusters (empty when nothing matched); ours: the render
  //! the matches start from, skeleton: its joints (joints_in).
  std::vector<BoneCluster> clusters_of(const std::vector<VertexMatch>& m, const ViewRender& ours,
                                       const BoneJoints2D* skeleton, nlohmann::json& info) {
    info["matches"] = m.size();
    if (m.empty()) return {};
    const BoneVerificationOptions& v = o.correspondence.verify;
    const BoneCorrespondence bc = bone_correspondence(model.vertex_bone(), model.bone_count(), m,
                                                      o.correspondence, {&ours.pixels, skeleton});
    info["bones"] = bc.clusters.size();
    info["dropped_score"] = bc.dropped_score;
    info["dropped_small"] = bc.dropped_small;
    info["dropped_outlier"] = bc.dropped_outlier;
    if (v.inlier_px > 0) info["dropped_geometry"] = bc.dropped_geometry;
    if (v.inlier_px > 0 && v.joint_px > 0) info["dropped_joints"] = bc.dropped_joints;
    return bc.clusters;
  }

  //! Ring choice on small images; the chosen views' cameras at full size.
  RingChoice choose(int stage2_count, std::uint64_t seed) {
    RingChoice c =
        choose_ring_views(posed(params), job.scene, stats_ring, o.stage1.view, stage2_count, seed);
    const double d = fitting_distance(c.sphere, ring);
    for (RingView& v : c.views)
      v.camera = orbit_camera(c.sphere, v.azimuth_deg, v.elevation_deg, d, ring);
    return c;
  }

  //! An accepted stage-1 proposal and its first bone clusters; tried: its proposals entry.
  struct Stage1Candidate {
    Proposal proposal;
    std::vector<BoneCluster> clusters;
    nlohmann::json tried;
  };
  void stage1();
  std::vector<Stage1Candidate> stage1_candidates(const ProposalView& view, const ViewRender& ours,
                                                 nlohmann::json& record, double& propose_s);
  //! Stage 1's blocks on one candidate from the current pose (record: the stage's; views:
  //! the last views fitted). Returns L_BC at the pose reached, infinite when the first block
  //! was refused (the candidate explained nothing).
  double stage1_fit(const Stage1Candidate& candidate, const ProposalView& view, bool pull,
                    nlohmann::json& record, std::vector<FitView>& views);
  //! CorrespondenceInput::rematch of a stage-2 round's first match: 1 from
  //! Stage2Config::guided_from_round on (its re-match blocks count on from there), else 0.
  int guided_offset(int round) const {
    const int g = o.stage2.guided_from_round;
    return g > 0 && round + 1 >= g ? 1 : 0;
  }
  //! The views' matches against proposal p at the current pose (ours: its renders), filtered
  //! by epsilon; per-view records go to per, the filter's result is returned.
  ViewFilterResult match_views(const std::vector<ProposalView>& views,
                               const std::vector<ViewRender>& ours, const Proposal& p, double eps,
                               const std::string& tag, nlohmann::json& per,
                               std::vector<FitView>& kept, int rematch = 0);
  void stage2_round(int round);
  std::vector<FitView> stage2_attempt(int round, int attempt,
                                      const std::vector<ProposalView>& views,
                                      const std::vector<ViewRender>& ours, double gamma, double eps,
                                      nlohmann::json& attempts, double& propose_s, Proposal& used);
  void settle();
};

void Run::settle() {
  const std::vector<Vec3> v = posed(params).vertices;
  const BoundingSphere s = bounding_sphere(v);
  const auto lowest = [&](const Vec3& shift) {
    double m = std::numeric_limits<double>::infinity();
    for (const Vec3& x : v) m = std::min(m, job.sdf.sample(x + shift));
    return m;
  };
  const double before = lowest(Vec3::Zero());
  result.settle = {{"min_psi_before", before}, {"moved", false}};
  if (!(before > 0) || before > o.settle_limit * s.radius) return;
  // Drop along -Y (gravity) until the lowest vertex touches: psi falls about as fast as the
  // drop over a floor, less over slopes, so a few steps close the gap.
  Vec3 shift = Vec3::Zero();
  for (int i = 0; i < 8; ++i) {
    const double gap = lowest(shift);
    if (gap <= 0) break;
    shift.y() -= gap + o.settle_depth * s.radius;
    if (-shift.y() > o.settle_limit * s.radius) return;
  }
  FitParameters moved = params;
  moved.T.translation += shift;
  std::vector<Vec3> w = v;
  for (Vec3& x : w) x += shift;
  const PhysicalMetrics m = physical_metrics(job.sdf, w, o.metrics);
  result.settle["drop"] = -shift.y();
  result.settle["non_collision_after"] = m.non_collision;
  const bool keep = m.contact > 0 && m.non_collision >= 0.99;
  result.settle["moved"] = keep;
  if (keep) params = moved;
  log(1,
      format("settle: lowest vertex %.4f m above the scene, dropped %.4f m", before, -shift.y()) +
          (keep ? "" : " (reverted: it would penetrate)"));
}

// Proposals for the stage-1 view until the verifier has accepted Stage1Config::candidates
// whose bones match (one from a source that makes no more on its own), or the attempts run
// out; throws SolverError when none was. Records every proposal tried.
std::vector<Run::Stage1Candidate> Run::stage1_candidates(const ProposalView& view,
                                                         const ViewRender& ours,
                                                         nlohmann::json& record,
                                                         double& propose_s) {
  const Stage1Config& c = o.stage1;
  const std::size_t want = svc.source->makes_more() ? static_cast<std::size_t>(c.candidates) : 1;
  nlohmann::json tried = nlohmann::json::array();
  std::vector<Stage1Candidate> found;
  for (int attempt = 0; attempt < c.max_attempts && found.size() < want; ++attempt) {
    // One seed per request: the verifier stops at the first good proposal, so the rest of
    // the N are never made (a server answers each seed the same either way).
    for (int i = 0; i < c.proposals && found.size() < want; ++i) {
      ProposalRequest req{1,
                          0,
                          attempt,
                          {view},
                          prompt,
                          1.0,
                          {o.seed + static_cast<std::uint64_t>(attempt * c.proposals + i)}};
      req.proposal = attempt * c.proposals + i;
      const auto tp = Clock::now();
      std::vector<Proposal> props = svc.source->propose(req);
      propose_s += since(tp);
      Proposal& p = props.at(0);
      const std::string file = "views/stage1_proposal_a" + std::to_string(attempt) + "_s" +
                               std::to_string(p.seed) + ".png";
      image(file, p.images.at(0));
      nlohmann::json t = {
          {"attempt", attempt}, {"seed", p.seed}, {"image", file}, {"note", p.note}};
      const Verdict v = svc.verifier ? svc.verifier->verify(p.images[0], prompt)
                                     : Verdict{true, "no verifier: accepted"};
      t["valid"] = v.valid;
      t["reason"] = v.reason;
      log(1, "stage 1: proposal seed " + std::to_string(p.seed) +
                 (v.valid ? " accepted" : " rejected") +
                 (v.reason.empty() ? "" : " (" + v.reason + ")") + "; " + p.note);
      if (v.valid) {
        const VertexPixels* exact = p.vertices.empty() ? nullptr : &p.vertices[0];
        std::vector<BoneCluster> kept = clusters(view, ours, p.images[0], exact, t);
        if (kept.empty()) t["reason"] = v.reason + "; no bone correspondences, not used";
        if (!kept.empty()) found.push_back({std::move(p), std::move(kept), t});
      }
      tried.push_back(t);
    }
  }
  record["proposals"] = tried;
  if (found.empty())
    throw SolverError("stage 1: no usable proposal in " + std::to_string(tried.size()) +
                      " proposals over " + std::to_string(c.max_attempts) +
                      " attempts (the verifier rejected them or nothing matched); raise "
                      "--max-attempts or change the prompt");
  return found;
}

double Run::stage1_fit(const Stage1Candidate& candidate, const ProposalView& view, bool pull,
                       nlohmann::json& record, std::vector<FitView>& views) {
  const Stage1Config& c = o.stage1;
  const Camera& camera = view.camera;
  const Proposal& p = candidate.proposal;
  const VertexPixels* exact = p.vertices.empty() ? nullptr : &p.vertices[0];
  const Vec3 depth = c.fixed_depth ? camera.viewing_direction() : Vec3::Zero();
  views = {FitView{camera, candidate.clusters}};
  // Stage1Config::rematch: each block after the first matches the proposal again from the
  // pose the previous block reached (block 0 is the paper's single match).
  fit_blocks(
      c.rematch, c.steps, views, c.translate, pull, record,
      [&](int b, nlohmann::json& rematched) -> std::vector<FitView> {
        const ViewRender now = render_view(posed(params), job.scene, camera, o.supersample);
        nlohmann::json info = {{"block", b}};
        std::vector<BoneCluster> again =
            clusters({camera, now.layers.rgb, view.mask}, now, p.images.at(0), exact, info, b);
        info["bones"] = again.size();
        rematched.push_back(info);
        if (again.empty()) return {};
        return {FitView{camera, std::move(again)}};
      },
      depth);
  if (record.value("refused_block", -1) == 0) return std::numeric_limits<double>::infinity();
  return result.terms.bc;
}

void Run::stage1() {
  const auto t0 = Clock::now();
  double propose_s = 0;
  const Stage1Config& c = o.stage1;
  const RingChoice choice = choose(0, o.seed);
  const RingView& rv = choice.views[choice.stage1];
  const ViewRender ours = render_view(object, job.scene, rv.camera, o.supersample);
  ProposalView view{rv.camera, ours.layers.rgb,
                    dilate_mask(ours.layers.object_mask,
                                default_dilation_radius(o.image_size, o.image_size, c.dilation))};
  image("views/stage1_render.png", view.render);
  image("views/stage1_mask.png", view.mask);
  log(0, "stage 1: view " + std::to_string(choice.stage1) +
             format(" (azimuth %.0f, elevation %.0f, occlusion %.3f)", rv.azimuth_deg,
                    rv.elevation_deg, choice.stats[choice.stage1].occlusion));
  nlohmann::json record = {{"view",
                            {{"index", choice.stage1},
                             {"azimuth_deg", rv.azimuth_deg},
                             {"elevation_deg", rv.elevation_deg},
                             {"occlusion", choice.stats[choice.stage1].occlusion},
                             {"camera", to_json(rv.camera)}}}};
  const std::vector<Stage1Candidate> found = stage1_candidates(view, ours, record, propose_s);
  const bool pull = pull_contact(true, record);
  // Stage1Config::candidates: each candidate is fitted from the same start, and the one whose
  // fit explains its own targets best (lowest L_BC) is kept; ties keep the earlier.
  const FitState start = fit_state();
  FitState best_state;
  nlohmann::json best_record;
  std::vector<FitView> fit_views;
  std::size_t best = 0;
  double best_bc = 0;
  nlohmann::json summary = nlohmann::json::array();
  for (std::size_t k = 0; k < found.size(); ++k) {
    restore(start);
    nlohmann::json rec = record;
    std::vector<FitView> views;
    const double bc = stage1_fit(found[k], view, pull, rec, views);
    summary.push_back({{"seed", found[k].proposal.seed},
                       {"image", found[k].tried["image"]},
                       {"bones", views[0].clusters.size()},
                       {"bc", std::isfinite(bc) ? nlohmann::json(bc) : nlohmann::json("refused")}});
    if (k == 0 || bc < best_bc) {
      best = k;
      best_bc = bc;
      best_state = fit_state();
      best_record = std::move(rec);
      fit_views = std::move(views);
    }
  }
  restore(std::move(best_state));
  record = std::move(best_record);
  const Stage1Candidate& kept = found[best];
  svc.source->accept(kept.proposal.info);
  result.proposal = kept.proposal.info;
  record["proposal"] = kept.tried;
  record["proposal_info"] = kept.proposal.info;
  image("views/stage1_overlay.png",
        correspondence_overlay(view.render, kept.proposal.images[0], kept.clusters, ours.pixels));
  if (found.size() > 1) {
    record["candidates"] = summary;
    record["candidate_kept"] = best;
    const auto bc_text = [&](std::size_t k) {
      const nlohmann::json& bc = summary[k]["bc"];
      return bc.is_number() ? format("%.0f px^2", bc.get<double>()) : std::string("refused");
    };
    std::string others;
    for (std::size_t k = 0; k < found.size(); ++k)
      if (k != best) others += (others.empty() ? "" : ", ") + bc_text(k);
    log(0, format("stage 1: %zu candidate proposals fitted; kept seed %llu (L_BC ", found.size(),
                  static_cast<unsigned long long>(kept.proposal.seed)) +
               bc_text(best) + "; the others " + others + ")");
  }
  result.seconds["stage1"] = since(t0);
  result.seconds["stage1_proposals"] = propose_s;
  log(0, "stage 1: " + std::to_string(fit_views[0].clusters.size()) + " bones matched, " +
             std::to_string(record.value("steps_done", 0)) + " steps" +
             format(", L_BC %.1f px^2, L_SDF %.4f, %.2f s", result.terms.bc, result.terms.sdf,
                    since(t0)));
  finish("stage1", record);
}

ViewFilterResult Run::match_views(const std::vector<ProposalView>& views,
                                  const std::vector<ViewRender>& ours, const Proposal& p,
                                  double eps, const std::string& tag, nlohmann::json& per,
                                  std::vector<FitView>& kept, int rematch) {
  std::vector<FitView> fv;
  std::vector<int> fv_index;
  // All views in one call: a learned extractor runs the images as one batch.
  std::vector<CorrespondenceInput> inputs;
  std::vector<BoneJoints2D> skeletons;
  skeletons.reserve(views.size());
  for (const ProposalView& v : views) skeletons.push_back(joints_in(v.camera));
  for (std::size_t k = 0; k < views.size(); ++k) {
    inputs.push_back(input_of(views[k], ours[k], p.images.at(k),
                              p.vertices.empty() ? nullptr : &p.vertices[k], rematch));
    if (!skeletons[k].joint.empty()) inputs.back().skeleton = &skeletons[k];
  }
  const std::vector<std::vector<VertexMatch>> matches = svc.correspondence->match_views(inputs);
  if (matches.size() != views.size())
    throw InvalidInput(svc.correspondence->name() +
                       " correspondence: " + std::to_string(matches.size()) + " match lists for " +
                       std::to_string(views.size()) + " views");
  for (std::size_t k = 0; k < views.size(); ++k) {
    nlohmann::json info = {{"view", k}};
    std::vector<BoneCluster> cl = clusters_of(matches[k], ours[k], inputs[k].skeleton, info);
    if (!cl.empty()) {
      if (!tag.empty())
        image(tag + "_v" + std::to_string(k) + "_overlay.png",
              correspondence_overlay(views[k].render, p.images[k], cl, ours[k].pixels));
      fv.push_back({views[k].camera, std::move(cl)});
      fv_index.push_back(static_cast<int>(k));
    }
    per.push_back(info);
  }
  ViewFilterResult filt;
  filt.status = ViewFilterStatus::none_passed;
  if (!fv.empty()) {
    const std::vector<double> losses = view_losses(model, fv, params, o.fit.loss);
    filt = filter_views(losses, {eps, o.stage2.keep_ratio});
    for (std::size_t i = 0; i < fv.size(); ++i) {
      per[fv_index[i]]["loss"] = losses[i];
      per[fv_index[i]]["kept"] = static_cast<bool>(filt.kept[i]);
      if (filt.kept[i]) kept.push_back(fv[i]);
    }
  }
  return filt;
}

// One stage-2 proposal for the round's views, matched per view and filtered by epsilon; the
// views that pass (none: the caller asks again). Records the attempt; used is the proposal.
std::vector<FitView> Run::stage2_attempt(int round, int attempt,
                                         const std::vector<ProposalView>& views,
                                         const std::vector<ViewRender>& ours, double gamma,
                                         double eps, nlohmann::json& attempts, double& propose_s,
                                         Proposal& used) {
  const std::string tag = "views/stage2_r" + std::to_string(round + 1);
  std::vector<FitView> kept;
  ProposalRequest req{2,
                      round,
                      attempt,
                      views,
                      prompt,
                      gamma,
                      {o.seed + 1000 * static_cast<std::uint64_t>(round + 1) + attempt}};
  const auto tp = Clock::now();
  const std::vector<Proposal> props = svc.source->propose(req);
  propose_s += since(tp);
  used = props.at(0);
  const Proposal& p = used;
  for (std::size_t k = 0; k < views.size(); ++k)
    image(tag + "_v" + std::to_string(k) + "_proposal.png", p.images.at(k));
  nlohmann::json per = nlohmann::json::array();
  const ViewFilterResult filt =
      match_views(views, ours, p, eps, tag, per, kept, guided_offset(round));
  attempts.push_back({{"attempt", attempt},
                      {"seed", p.seed},
                      {"views", per},
                      {"status", filt.status == ViewFilterStatus::ok ? "ok" : "none_passed"},
                      {"note", filt.note}});
  log(1, "stage 2 round " + std::to_string(round + 1) + ": attempt " + std::to_string(attempt) +
             ", " + (filt.note.empty() ? "no view matched" : filt.note));
  return kept;
}

void Run::stage2_round(int round) {
  const auto t0 = Clock::now();
  double propose_s = 0;
  const Stage2Config& c = o.stage2;
  const double gamma = round_gamma(c, round);
  const double eps = scaled_epsilon(c, o.image_size);
  const RingChoice choice = choose(c.views, o.seed + 1 + round);
  std::vector<ProposalView> views;
  std::vector<ViewRender> ours;
  nlohmann::json vj = nlohmann::json::array();
  const std::string tag = "views/stage2_r" + std::to_string(round + 1);
  for (std::size_t k = 0; k < choice.stage2.size(); ++k) {
    const RingView& rv = choice.views[choice.stage2[k]];
    ours.push_back(render_view(object, job.scene, rv.camera, o.supersample));
    const Image mask = dilate_mask(ours.back().layers.object_mask,
                                   default_dilation_radius(o.image_size, o.image_size, c.dilation));
    views.push_back({rv.camera, ours.back().layers.rgb, mask});
    image(tag + "_v" + std::to_string(k) + "_render.png", views.back().render);
    vj.push_back({{"index", choice.stage2[k]},
                  {"azimuth_deg", rv.azimuth_deg},
                  {"elevation_deg", rv.elevation_deg},
                  {"camera", to_json(rv.camera)}});
  }
  nlohmann::json record = {{"round", round + 1}, {"gamma", gamma}, {"epsilon", eps}, {"views", vj}};
  log(0, "stage 2 round " + std::to_string(round + 1) +
             format(": gamma %.2f, %.0f views, epsilon %.0f px^2", gamma,
                    static_cast<double>(views.size()), eps));
  std::vector<FitView> kept_views;
  nlohmann::json attempts = nlohmann::json::array();
  Proposal used;
  for (int attempt = 0; attempt < c.max_attempts && kept_views.empty() && !views.empty(); ++attempt)
    kept_views = stage2_attempt(round, attempt, views, ours, gamma, eps, attempts, propose_s, used);
  record["attempts"] = attempts;
  if (kept_views.empty()) {
    record["status"] = "skipped";
    record["note"] = "no view passed epsilon in " + std::to_string(c.max_attempts) +
                     " proposals; the pose is kept as it was";
    keep_pose(record);
    log(0, "stage 2 round " + std::to_string(round + 1) + ": " + record["note"].get<std::string>());
  } else {
    record["status"] = "ok";
    const bool pull = pull_contact(false, record);
    // Stage2Config::rematch: after each block the round's views are rendered at the pose
    // reached, matched against the same proposal and filtered by epsilon again, so a view
    // epsilon dropped from afar can join once the pose is closer.
    const FitResult r = fit_blocks(
        c.rematch, c.steps, kept_views, true, pull, record,
        [&](int b, nlohmann::json& rematched) -> std::vector<FitView> {
          std::vector<ViewRender> now;
          std::vector<ProposalView> again_views;
          for (const ProposalView& v : views) {
            now.push_back(render_view(posed(params), job.scene, v.camera, o.supersample));
            again_views.push_back({v.camera, now.back().layers.rgb, v.mask});
          }
          nlohmann::json per = nlohmann::json::array();
          std::vector<FitView> again;
          const ViewFilterResult f =
              match_views(again_views, now, used, eps, "", per, again, guided_offset(round) + b);
          rematched.push_back({{"block", b}, {"views", per}, {"note", f.note}});
          return again;
        });
    log(0,
        "stage 2 round " + std::to_string(round + 1) + ": " + std::to_string(kept_views.size()) +
            " views kept" +
            format(", L_MVBC %.1f px^2, L_SDF %.4f, %.2f s", r.terms.bc, r.terms.sdf, since(t0)));
  }
  const std::string name = "stage2_round" + std::to_string(round + 1);
  result.seconds[name] = since(t0);
  result.seconds[name + "_proposals"] = propose_s;
  finish(name, record);
}

void check(const PipelineOptions& o) {
  const auto need = [](bool ok, const std::string& what) {
    if (!ok) throw InvalidInput(what);
  };
  need(o.image_size >= 16, "image size must be at least 16 pixels");
  need(o.stats_size >= 16, "the ring statistics size must be at least 16 pixels");
  need(o.supersample >= 1 && o.supersample <= 8, "supersample must be 1..8");
  need(o.stage1.proposals >= 1, "stage 1 needs at least one proposal per attempt");
  need(o.stage1.candidates >= 1, "stage 1 needs at least one candidate proposal");
  need(o.stage1.max_attempts >= 1 && o.stage2.max_attempts >= 1, "attempt limits must be >= 1");
  need(o.stage1.steps >= 0 && o.stage2.steps >= 0, "step counts must not be negative");
  need(o.stage2.rounds >= 0, "stage-2 rounds must not be negative");
  need(o.stage2.views >= 1, "stage 2 needs at least one view");
  need(o.stage1.rematch >= 1 && o.stage2.rematch >= 1, "match blocks (rematch) must be >= 1");
  need(o.stage2.guided_from_round >= 0, "the first guided stage-2 round must be >= 0");
  need(!(o.correspondence.verify.joint_px > 0) || o.correspondence.verify.inlier_px > 0,
       "the bone joint check (--verify-joint-px) compares verified bones: it needs --verify-px");
  need(o.stage2.epsilon > 0 && o.stage2.epsilon_image_size > 0, "epsilon must be positive");
  need(o.sdf_extent > 0, "the SDF extent must be positive");
  need(o.contact.margin >= 0, "the contact margin must not be negative");
}

}  // namespace

ContactPull contact_pull_from_name(const std::string& name) {
  if (name == "always") return ContactPull::always;
  if (name == "touching") return ContactPull::touching;
  if (name == "never") return ContactPull::never;
  throw InvalidInput("unknown contact pull rule \"" + name + "\" (always, touching or never)");
}

std::string contact_pull_name(ContactPull rule) {
  switch (rule) {
    case ContactPull::touching:
      return "touching";
    case ContactPull::never:
      return "never";
    case ContactPull::always:
      break;
  }
  return "always";
}

double scaled_epsilon(const Stage2Config& c, int image_size) {
  const double f = static_cast<double>(image_size) / c.epsilon_image_size;
  return c.epsilon * f * f;
}

double round_gamma(const Stage2Config& c, int round) {
  if (c.rounds <= 1) return c.gamma_start;
  return c.gamma_start + (c.gamma_end - c.gamma_start) * round / (c.rounds - 1);
}

PreparedScene prepare_scene(const RiggedAsset& asset, const TriangleMesh& scene,
                            const Similarity& placement, const PipelineOptions& o) {
  check(o);
  const auto t0 = Clock::now();
  PreparedScene job;
  job.asset = &asset;
  job.scene = &scene;
  job.placement = placement;
  Pose pose;
  pose.global = placement;
  job.rest = posed_mesh(asset, rest_state(asset), pose);
  if (job.rest.triangles.empty()) throw InvalidInput("the object has no triangles");
  const BoundingSphere s = bounding_sphere(job.rest.vertices);
  SdfOptions sdf = o.sdf;
  sdf.around = s.center;
  sdf.radius = o.sdf_extent * s.radius;
  // Lazy: a run samples only where the object goes (husky cases in the living room: 8-16%
  // of the cube), so a brick is computed when first read, with the eager build's values.
  // The ball of the rest pose's bounding sphere is read by nearly every run (the clip
  // search's candidates, the first fits): computed now, on all cores.
  sdf.lazy = true;
  job.sdf = build_scene_sdf(scene, sdf);
  job.sdf.compute_ball(s.center, s.radius);
  job.seconds = since(t0);
  return job;
}

PipelineResult run_pipeline(const PreparedScene& job, const std::string& prompt,
                            const PipelineServices& svc, const PipelineOptions& o) {
  check(o);
  if (!svc.source || !svc.correspondence)
    throw InvalidInput("the pipeline needs a proposal source and a correspondence");
  const auto t0 = Clock::now();
  Run run(job, prompt, svc, o);
  if (!run.resume("stage1")) {
    run.stage1();
  } else if (run.result.stages.back().contains("proposal_info")) {
    run.result.proposal = run.result.stages.back()["proposal_info"];
    svc.source->accept(run.result.proposal);
  }
  for (int r = 0; r < o.stage2.rounds; ++r)
    if (!run.resume("stage2_round" + std::to_string(r + 1))) run.stage2_round(r);
  if (o.settle_contact) run.settle();
  PipelineResult res = std::move(run.result);
  res.parameters = run.params;
  res.pose = to_pose(run.model, run.params);
  for (int b : run.model.translated_bone())
    res.translated_nodes.push_back(run.model.bone_node()[b]);
  res.metrics = physical_metrics(job.sdf, run.posed(run.params).vertices, o.metrics);
  res.seconds_total = since(t0);
  res.seconds["pipeline"] = res.seconds_total;
  return res;
}

namespace {

//! Every option but the bone verification.
nlohmann::json base_options_json(const PipelineOptions& o) {
  const Stage1Config& a = o.stage1;
  const Stage2Config& b = o.stage2;
  return {{"preset", preset_name(o.preset)},
          {"image_size", o.image_size},
          {"stats_size", o.stats_size},
          {"supersample", o.supersample},
          {"ring",
           {{"elevations_deg", o.ring.elevations_deg},
            {"azimuths", o.ring.azimuths},
            {"fov_y_deg", o.ring.fov_y_deg},
            {"margin", o.ring.margin}}},
          {"sdf", {{"resolution", o.sdf.resolution}, {"extent_radii", o.sdf_extent}}},
          {"stage1",
           {{"proposals", a.proposals},
            {"max_attempts", a.max_attempts},
            {"steps", a.steps},
            {"dilation", a.dilation},
            {"occlusion_tolerance", a.view.occlusion_tolerance},
            {"translate", a.translate},
            {"fixed_depth", a.fixed_depth},
            {"rematch", a.rematch},
            {"candidates", a.candidates}}},
          {"stage2",
           {{"rounds", b.rounds},
            {"views", b.views},
            {"gamma_start", b.gamma_start},
            {"gamma_end", b.gamma_end},
            {"steps", b.steps},
            {"epsilon", b.epsilon},
            {"epsilon_image_size", b.epsilon_image_size},
            {"epsilon_scaled", scaled_epsilon(b, o.image_size)},
            {"keep_ratio", b.keep_ratio},
            {"max_attempts", b.max_attempts},
            {"dilation", b.dilation},
            {"rematch", b.rematch},
            {"guided_from_round", b.guided_from_round}}},
          {"loss",
           {{"lambda_bc", o.fit.loss.lambda_bc},
            {"lambda_rp", o.fit.loss.lambda_rp},
            {"alpha", o.fit.loss.alpha},
            {"lambda_penetration", o.fit.loss.sdf.lambda_penetration},
            {"lambda_contact", o.fit.loss.sdf.lambda_contact},
            {"contact_pull", contact_pull_name(o.contact.rule)},
            {"contact_margin", o.contact.margin}}},
          {"learning_rates",
           {{"articulation", o.fit.learning_rates.articulation},
            {"translation", o.fit.learning_rates.translation},
            {"rotation", o.fit.learning_rates.rotation},
            {"log_scale", o.fit.learning_rates.log_scale},
            {"bone_translation", o.fit.learning_rates.bone_translation}}},
          {"dof",
           {{"translate", o.dof.translate},
            {"translate_bones", o.dof.translate_bones},
            {"clip_translation_tolerance", o.dof.clip_translation_tolerance},
            {"lambda_tp", o.fit.loss.lambda_tp},
            {"lambda_seam", o.fit.loss.lambda_seam}}},
          {"correspondence",
           {{"tau", o.correspondence.tau},
            {"std_factor", o.correspondence.std_factor},
            {"center", o.correspondence.center == FilterCenter::median ? "median" : "mean"},
            {"scale", o.correspondence.scale == FilterScale::median ? "median" : "rms"},
            {"filter_passes", o.correspondence.filter_passes},
            {"min_vertices", o.correspondence.min_vertices}}},
          {"trim",
           {{"factor", o.trim.factor},
            {"min_residual", o.trim.min_residual},
            {"min_bones", o.trim.min_bones}}},
          {"refuse_ratio", o.refuse_ratio},
          {"seed", o.seed},
          {"settle_contact",
           {{"on", o.settle_contact},
            {"limit_radii", o.settle_limit},
            {"depth_radii", o.settle_depth}}}};
}

}  // namespace

nlohmann::json options_json(const PipelineOptions& o) {
  nlohmann::json j = base_options_json(o);
  // Only when on, so that the records (and the bench's settings keys) of runs without it
  // stay as they were.
  const BoneVerificationOptions& v = o.correspondence.verify;
  if (v.inlier_px > 0)
    j["correspondence"]["verify"] = {
        {"inlier_px", v.inlier_px},     {"iterations", v.iterations},
        {"max_scale", v.max_scale},     {"min_fraction", v.min_fraction},
        {"min_inliers", v.min_inliers}, {"joint_px", v.joint_px}};
  return j;
}

}  // namespace a3syn
