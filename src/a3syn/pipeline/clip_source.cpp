#include "a3syn/pipeline/clip_source.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "a3syn/core/bounding_box.h"
#include "a3syn/core/errors.h"
#include "a3syn/core/format.h"
#include "a3syn/pipeline/view_render.h"
#include "a3syn/rig/clip_sampling.h"
#include "a3syn/rig/forward_kinematics.h"
#include "a3syn/rig/posed_mesh.h"

namespace a3syn {
namespace {

std::vector<std::string> clip_names(const RiggedAsset& a) {
  std::vector<std::string> n;
  for (const Clip& c : a.clips) n.push_back(c.name);
  return n;
}

RigState state_at(const RiggedAsset& a, int clip, double t) {
  return clip < 0 ? rest_state(a) : sample_clip(a, a.clips[clip], t);
}

bool same_cameras(const std::vector<Camera>& a, const std::vector<Camera>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Camera &x = a[i], &y = b[i];
    if (x.width != y.width || x.height != y.height || x.fx != y.fx || x.fy != y.fy ||
        x.cx != y.cx || x.cy != y.cy || x.near != y.near || x.R != y.R || x.t != y.t)
      return false;
  }
  return true;
}

}  // namespace

ClipProposalSource::ClipProposalSource(const RiggedAsset& asset, const TriangleMesh& scene,
                                       const SceneSdf& sdf, const Similarity& placement,
                                       const std::string& prompt, const ClipSourceOptions& o)
    : asset_(asset), scene_(scene), placement_(placement), options_(o) {
  if (o.time_samples < 1 || o.yaw_samples < 1)
    throw InvalidInput("clip source: time and yaw samples must be at least 1");
  data_ = prepare_skinning(asset);
  order_ = topological_order(asset);
  pick_ = pick_clip(clip_names(asset), prompt);
  Pose pose;
  pose.global = placement;
  const std::vector<Vec3> rest = skin_asset(asset, data_, order_, rest_state(asset), pose);
  const BoundingBox box = bounding_box(rest);
  pivot_ = Vec3(box.center().x(), box.lo.y(), box.center().z());
  const double diagonal = (box.hi - box.lo).norm();

  const double duration = pick_.clip >= 0 ? asset.clips[pick_.clip].duration : 0.0;
  const int nt = duration > 0 ? o.time_samples : 1;
  std::vector<double> psi;
  for (int i = 0; i < nt; ++i) {
    const double t = nt > 1 ? duration * i / (nt - 1) : 0.0;
    const RigState state = state_at(asset, pick_.clip, t);
    double action = 0;
    {
      const std::vector<Vec3> v = skin_asset(asset, data_, order_, state, pose);
      for (std::size_t i = 0; i < v.size(); ++i) action += (v[i] - rest[i]).norm();
      action = v.empty() || !(diagonal > 0) ? 0.0 : action / (v.size() * diagonal);
    }
    for (int k = 0; k < o.yaw_samples; ++k) {
      ClipCandidate c;
      c.time = t;
      c.yaw_offset_deg = 360.0 * k / o.yaw_samples;
      Pose p;
      p.global = turned(c.yaw_offset_deg);
      const std::vector<Vec3> v = skin_asset(asset, data_, order_, state, p);
      double lowest = std::numeric_limits<double>::infinity(), pen = 0;
      for (const Vec3& x : v) {
        const double s = sdf.sample(x);
        lowest = std::min(lowest, s);
        pen += std::max(0.0, -s);
      }
      c.min_psi = lowest;
      c.mean_penetration = v.empty() ? 0.0 : pen / v.size();
      c.score = o.penetration_weight * c.mean_penetration + std::abs(lowest);
      c.action = action;
      candidates_.push_back(c);
    }
  }
  double best = std::numeric_limits<double>::infinity();
  for (const ClipCandidate& c : candidates_) best = std::min(best, c.score);
  const double fits = best + o.scene_tolerance * diagonal;
  std::stable_sort(candidates_.begin(), candidates_.end(),
                   [&](const ClipCandidate& a, const ClipCandidate& b) {
                     const bool fa = a.score <= fits, fb = b.score <= fits;
                     if (fa != fb) return fa;
                     if (fa && a.action != b.action) return a.action > b.action;
                     return a.score < b.score;
                   });
  for (std::size_t r = 0; r < candidates_.size(); ++r) candidates_[r].rank = static_cast<int>(r);
}

Similarity ClipProposalSource::turned(double yaw_offset_deg) const {
  // x -> pivot + R_y(d) (placement(x) - pivot)
  const Similarity turn = Similarity::from_yaw(1.0, yaw_offset_deg, Vec3::Zero());
  const Mat3 Ry = rotation_from_axis_angle(turn.rotation);
  Similarity s = placement_;
  s.rotation = axis_angle_from_rotation(Ry * rotation_from_axis_angle(placement_.rotation));
  s.translation = pivot_ + Ry * (placement_.translation - pivot_);
  return s;
}

TriangleMesh ClipProposalSource::candidate_mesh(const ClipCandidate& c) const {
  Pose p;
  p.global = turned(c.yaw_offset_deg);
  const RigState state = state_at(asset_, pick_.clip, c.time);
  return posed_mesh(asset_, data_, order_, state, p);
}

nlohmann::json ClipProposalSource::describe(const ClipCandidate& c) const {
  const std::string clip = pick_.clip >= 0 ? asset_.clips[pick_.clip].name : std::string();
  const std::string why = format(
      "rank %d of %zu: time %.3f s, yaw %+.0f deg; lowest psi %.4f m, mean penetration %.5f m, "
      "scene score %.4f, away from rest %.3f",
      c.rank + 1, candidates_.size(), c.time, c.yaw_offset_deg, c.min_psi, c.mean_penetration,
      c.score, c.action);
  return {{"clip", clip},
          {"rule", pick_.rule},
          {"fallback", pick_.fallback},
          {"clip_reason", pick_.reason},
          {"time", c.time},
          {"yaw_offset_deg", c.yaw_offset_deg},
          {"rank", c.rank},
          {"score", c.score},
          {"min_psi", c.min_psi},
          {"mean_penetration", c.mean_penetration},
          {"action", c.action},
          {"reason", why}};
}

nlohmann::json ClipProposalSource::settings() const {
  return {{"time_samples", options_.time_samples},
          {"yaw_samples", options_.yaw_samples},
          {"penetration_weight", options_.penetration_weight},
          {"scene_tolerance", options_.scene_tolerance},
          {"clip", pick_.clip >= 0 ? asset_.clips[pick_.clip].name : std::string()},
          {"clip_reason", pick_.reason}};
}

std::vector<Proposal> ClipProposalSource::propose(const ProposalRequest& r) {
  std::vector<Proposal> out;
  for (std::size_t i = 0; i < r.seeds.size(); ++i) {
    const int rank =
        r.stage == 1 ? static_cast<int>((r.proposal + i) % candidates_.size()) : accepted_;
    const ClipCandidate& c = candidates_[rank];
    std::vector<Camera> cameras;
    for (const ProposalView& v : r.views) cameras.push_back(v.camera);
    if (rank != last_rank_ || !same_cameras(cameras, last_cameras_)) {
      last_ = render_proposal(candidate_mesh(c), &scene_, r.views, 0, options_.supersample);
      last_rank_ = rank;
      last_cameras_ = std::move(cameras);
    }
    Proposal p = last_;
    p.seed = r.seeds[i];
    p.info = describe(c);
    p.note = p.info["clip"].get<std::string>() + " " + p.info["reason"].get<std::string>();
    out.push_back(std::move(p));
  }
  return out;
}

void ClipProposalSource::accept(const nlohmann::json& info) {
  if (info.is_object() && info.contains("rank") && info["rank"].is_number_integer()) {
    const int r = info["rank"].get<int>();
    if (r >= 0 && r < static_cast<int>(candidates_.size())) accepted_ = r;
  }
}

}  // namespace a3syn
