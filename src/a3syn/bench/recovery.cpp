#include "a3syn/bench/recovery.h"

#include <cmath>
#include <numbers>
#include <random>

#include "a3syn/bench/match_corruption.h"
#include "a3syn/bench/pose_error.h"
#include "a3syn/bench/synthetic_targets.h"
#include "a3syn/core/bounding_box.h"
#include "a3syn/core/errors.h"
#include "a3syn/core/random_vec.h"
#include "a3syn/optim/fit_pose.h"
#include "a3syn/rig/clip_sampling.h"
#include "a3syn/rig/forward_kinematics.h"
#include "a3syn/rig/freeze_pose.h"

namespace a3syn {

namespace {

double mean_over(const std::vector<int>& ids, const std::vector<double>& values) {
  double s = 0.0;
  for (int i : ids) s += values[i];
  return ids.empty() ? 0.0 : s / static_cast<double>(ids.size());
}

// The clip the target pose comes from: o.clip, or the first.
const Clip& recovery_clip(const RiggedAsset& asset, const RecoveryOptions& o) {
  if (asset.skins.empty())
    throw InvalidInput(asset.source.string() + ": the asset has no skin to fit");
  if (asset.clips.empty())
    throw InvalidInput(asset.source.string() +
                       ": the asset has no clip to take a target pose from");
  if (o.clip.empty()) return asset.clips.front();
  const int c = asset.find_clip(o.clip);
  if (c < 0) throw InvalidInput(asset.source.string() + ": no clip named " + o.clip);
  return asset.clips[c];
}

// The clip's pose at t; with rotations_only its rotations on the rest translations and scales.
RigState target_rig_state(const RiggedAsset& asset, const Clip& clip, double t,
                          const RigState& rest, bool rotations_only) {
  RigState target_state = sample_clip(asset, clip, t);
  if (rotations_only)
    for (std::size_t n = 0; n < target_state.locals.size(); ++n) {
      const Quat r = target_state.locals[n].rotation;
      target_state.locals[n] = rest.locals[n];
      if (!rest.locals[n].use_matrix) target_state.locals[n].rotation = r;
    }
  return target_state;
}

// Node n's clip rotation relative to its rest rotation.
Quat relative_rotation(const RigState& rest, const RigState& target, int n) {
  return rest.locals[n].rotation.normalized().conjugate() * target.locals[n].rotation.normalized();
}

// The skinned vertices of the model's rest pose, untransformed.
BoundingBox rest_box(const Articulation& model) {
  ChainState st;
  chain_forward_matrices(model, rest_parameters(model, Similarity{}), st);
  chain_forward_vertices(model, st);
  return bounding_box(st.y);
}

// Cameras on a ring around the target, 25 degrees up, filling about half the image, each
// with exact matches of its visible target vertices (view o.mirrored_view mirrored along the
// body axis, o.outlier_fraction moved to random pixels); their targets go into res.targets.
std::vector<FitView> target_views(const Articulation& model, const std::vector<Vec3>& target_y,
                                  const Vec3& body_axis, const RecoveryOptions& o,
                                  std::mt19937& rng, std::uniform_real_distribution<double>& uni,
                                  RecoveryResult& res) {
  const BoundingBox box = bounding_box(target_y);
  const Vec3 center = box.center();
  const double fov = 40.0;
  // The box diagonal spans about 60% of the image height.
  const double distance =
      0.85 * (box.hi - box.lo).norm() / std::tan(0.5 * fov * std::numbers::pi / 180.0);
  // The ring starts 45 degrees off the head-to-tail axis, so every view sees the body
  // obliquely.
  const double axis_azimuth = std::atan2(body_axis.x(), body_axis.z()) * 180.0 / std::numbers::pi;
  const double ring0 = axis_azimuth + 45.0 + 20.0 * (uni(rng) - 0.5);
  std::vector<FitView> views;
  for (int c = 0; c < o.views; ++c) {
    FitView view;
    view.camera = orbit_camera(center, distance, ring0 + 360.0 * c / o.views, 25.0, o.image_size,
                               o.image_size, fov);
    const std::vector<int> vis =
        visible_vertices(view.camera, target_y, model.skinning().triangles, o.visibility);
    if (c == 0) res.visible_vertices = static_cast<int>(vis.size());
    std::vector<VertexMatch> matches = exact_matches(view.camera, target_y, vis);
    if (c == o.mirrored_view) {
      // Head-to-tail: the target mirrored through its centre along the body axis, projected.
      for (VertexMatch& m : matches) {
        const Vec3& y = target_y[m.vertex];
        m.pixel = project(view.camera, y - 2.0 * (y - center).dot(body_axis) * body_axis);
      }
    }
    move_to_random_pixels(matches, o.outlier_fraction, o.image_size, o.image_size, {}, rng);
    view.clusters =
        bone_correspondence(model.vertex_bone(), model.bone_count(), matches, o.correspondence)
            .clusters;
    res.targets.push_back({view.camera, matches});
    views.push_back(std::move(view));
  }
  return views;
}

// The clip's own rotations as articulation under the target similarity: what the parameters
// can express at best (clips also move and scale joints, which A cannot).
FitParameters oracle_parameters(const RiggedAsset& asset, const Articulation& model,
                                const DegreesOfFreedom& dof, const RigState& rest,
                                const RigState& target_state, const Similarity& target_placement,
                                double scale, const RecoveryOptions& o) {
  FitParameters oracle = rest_parameters(model, target_placement);
  for (int b = 0; b < model.bone_count(); ++b) {
    const Eigen::AngleAxisd aa(relative_rotation(rest, target_state, model.bone_node()[b]));
    oracle.A[b] = aa.axis() * aa.angle();
  }
  // The main root's clip translation is carried by the similarity (rig/degrees_of_freedom.h);
  // translated bones outside its subtree do not move with it and take it back.
  const std::vector<Mat4> rest_world =
      forward_kinematics(asset, topological_order(asset), rest, {});
  auto parent_linear = [&](int n) {
    const int par = asset.nodes[n].parent;
    return par >= 0 ? Mat3(rest_world[par].topLeftCorner<3, 3>()) : Mat3(Mat3::Identity());
  };
  Vec3 shift = Vec3::Zero();
  const int main_root = dof.main_root;
  if (o.dof.translate && o.dof.translate_bones.empty() && main_root >= 0) {
    shift = parent_linear(main_root) *
            (target_state.locals[main_root].translation - rest.locals[main_root].translation);
    oracle.T.translation += scale * rotation_from_axis_angle(target_placement.rotation) * shift;
  }
  for (int k = 0; k < model.translated_count(); ++k) {
    const int n = model.bone_node()[model.translated_bone()[k]];
    Vec3 d = target_state.locals[n].translation - rest.locals[n].translation;
    bool under_main = false;
    for (int q = n; q >= 0 && !under_main; q = asset.nodes[q].parent) under_main = q == main_root;
    if (!under_main) d -= parent_linear(n).inverse() * shift;
    oracle.D[k] = d / model.translation_unit()[k];
  }
  return oracle;
}

// Bones whose clip translation (relative to the rest size `native`) or scale differs from rest.
int moved_bones(const Articulation& model, const RigState& rest, const RigState& target_state,
                double native) {
  int moved = 0;
  for (int b = 0; b < model.bone_count(); ++b) {
    const int n = model.bone_node()[b];
    if ((rest.locals[n].translation - target_state.locals[n].translation).norm() > 1e-6 * native ||
        (rest.locals[n].scale - target_state.locals[n].scale).norm() > 1e-6)
      ++moved;
  }
  return moved;
}

// Stage 1 in view 0 from `initial`, then stage 2 over the views the epsilon filter keeps
// (none kept: stage 2 ends where stage 1 did).
void run_stages(const Articulation& model, const std::vector<FitView>& views,
                const FitParameters& initial, const RecoveryOptions& o, RecoveryResult& res) {
  FitOptions f1 = o.fit;
  f1.steps = o.stage1_steps;
  if (!o.stage1_translations) f1.learning_rates.bone_translation = 0.0;
  if (o.stage1_fixed_depth) f1.fixed_translation_direction = views[0].camera.viewing_direction();
  res.stage1 = fit(model, {views[0]}, nullptr, initial, f1);
  FitOptions f2 = o.fit;
  f2.steps = o.stage2_steps;
  res.view_loss = view_losses(model, views, res.stage1.parameters, f2.loss);
  res.view_filter.kept.assign(views.size(), true);
  if (views.size() > 1) res.view_filter = filter_views(res.view_loss, o.view_filter);
  res.view_kept = res.view_filter.kept;
  if (res.view_filter.status == ViewFilterStatus::none_passed) {
    res.stage2 = res.stage1;
    res.stage2.log.clear();
    res.stage2.steps_done = 0;
    res.stage2.message = res.view_filter.note;
  } else {
    res.stage2 = fit(model, kept_views(views, res.view_kept), nullptr, res.stage1.parameters, f2);
  }
}

}  // namespace

RiggedAsset fitted_asset(const RiggedAsset& asset, const Articulation& m, const FitParameters& p) {
  return freeze_pose(asset, rest_state(asset), to_pose(m, p));
}

std::vector<int> leaf_bones(const Articulation& model) {
  std::vector<bool> has_child(model.bone_count(), false);
  for (int b = 0; b < model.bone_count(); ++b)
    for (int p = model.parent()[model.bone_node()[b]]; p >= 0; p = model.parent()[p])
      if (model.node_bone()[p] >= 0) {
        has_child[model.node_bone()[p]] = true;
        break;
      }
  std::vector<int> out;
  for (int b = 0; b < model.bone_count(); ++b)
    if (!has_child[b]) out.push_back(b);
  return out;
}

RecoveryResult run_recovery(const RiggedAsset& asset, const RecoveryOptions& o) {
  const Clip& clip = recovery_clip(asset, o);
  const double t = o.time >= 0 ? o.time : 0.4 * clip.duration;
  const RigState rest = rest_state(asset);
  const RigState target_state = target_rig_state(asset, clip, t, rest, o.rotations_only);
  const DegreesOfFreedom dof = degrees_of_freedom(asset, o.dof);
  const Articulation model(asset, rest, dof);
  const Articulation target_model(asset, target_state);
  const int B = model.bone_count();

  // Native size of the rest pose; the target similarity scales it to about one metre.
  const BoundingBox rest_bounds = rest_box(model);
  const Vec3 rest_size = rest_bounds.size();
  const double native = rest_size.maxCoeff();
  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const double scale = (0.8 + 0.4 * uni(rng)) / native;
  const double yaw = 360.0 * uni(rng);
  const Vec3 draw = random_vec3(uni, rng);
  const Vec3 trans(draw.x() - 0.5, 0.2 * draw.y(), draw.z() - 0.5);
  const Similarity target_placement = Similarity::from_yaw(scale, yaw, trans);

  RecoveryResult res;
  res.body_length = native * scale;
  res.bone_level = model.bone_level();
  res.translation_dofs = model.translated_count();
  const std::vector<int> counted = weighted_bones(model);
  res.counted_joints = static_cast<int>(counted.size());
  // Target: clip state, no extra articulation, under target_placement.
  ChainState tst;
  chain_forward_matrices(target_model, rest_parameters(B, target_placement), tst);
  chain_forward_vertices(target_model, tst);
  const std::vector<Vec3> target_joints = bone_positions(target_model, tst);
  for (int b = 0; b < B; ++b) {
    const Eigen::AngleAxisd rel(relative_rotation(rest, target_state, model.bone_node()[b]));
    res.target_angle_deg.push_back(rel.angle() * 180.0 / std::numbers::pi);
  }
  // Head-to-tail axis: the longer horizontal side of the rest box, turned by the target yaw.
  const Vec3 native_axis = rest_size.x() >= rest_size.z() ? Vec3::UnitX() : Vec3::UnitZ();
  const Vec3 body_axis = rotation_from_axis_angle(target_placement.rotation) * native_axis;
  const std::vector<FitView> views = target_views(model, tst.y, body_axis, o, rng, uni, res);

  const FitParameters initial =
      rest_parameters(model, Similarity::from_yaw(scale, yaw + o.yaw_error_deg, trans));
  auto joint_error = [&](const FitParameters& p) {
    ChainState s;
    chain_forward_matrices(model, p, s);
    return mean_joint_error(bone_positions(model, s), target_joints, counted) / res.body_length;
  };
  res.initial_error = joint_error(initial);
  res.initial = initial;
  const FitParameters oracle =
      oracle_parameters(asset, model, dof, rest, target_state, target_placement, scale, o);
  res.oracle_error = joint_error(oracle);
  ChainState os;
  chain_forward_matrices(model, oracle, os);
  res.oracle_seam_gap = seam_loss(model, os, 0.0, nullptr).max_gap;
  res.translated_bones = moved_bones(model, rest, target_state, native);

  run_stages(model, views, initial, o, res);
  res.stage1_error = joint_error(res.stage1.parameters);
  res.final_error = joint_error(res.stage2.parameters);
  res.seam_gap = res.stage2.terms.seam_gap;
  for (int b = 0; b < B; ++b)
    res.final_angle_deg.push_back(res.stage2.parameters.A[b].norm() * 180.0 / std::numbers::pi);
  const std::vector<int> leaves = leaf_bones(model);
  res.mean_leaf_angle_deg = mean_over(leaves, res.final_angle_deg);
  res.mean_leaf_target_angle_deg = mean_over(leaves, res.target_angle_deg);
  return res;
}

}  // namespace a3syn
