#include "a3syn/rig/degrees_of_freedom.h"

#include <algorithm>
#include <map>
#include <set>

#include "a3syn/core/bounding_box.h"
#include "a3syn/core/errors.h"
#include "a3syn/core/format.h"
#include "a3syn/rig/forward_kinematics.h"
#include "a3syn/rig/lbs.h"
#include "a3syn/rig/posed_asset.h"

namespace a3syn {

double rest_body_length(const RiggedAsset& asset, const SkinningData& data, const RigState& state) {
  const std::vector<Vec3> v = skin_asset(asset, data, topological_order(asset), state, Pose{});
  const double l = bounding_box(v).longest_side();
  return l > 0.0 ? l : 1.0;
}

std::vector<int> DegreesOfFreedom::translated_nodes() const {
  std::vector<int> out;
  for (const TranslatedBone& t : translated) out.push_back(t.node);
  return out;
}

namespace {

// Largest distance of a translation channel's values from the rest offset, local units.
double channel_deviation(const AnimationSampler& s, const Vec3& rest) {
  const int stride = s.interpolation == Interpolation::CubicSpline ? 9 : 3;
  const int offset = s.interpolation == Interpolation::CubicSpline ? 3 : 0;
  double d = 0.0;
  for (std::size_t i = offset; i + 3 <= s.output.size(); i += stride)
    d = std::max(d, (Vec3(s.output[i], s.output[i + 1], s.output[i + 2]) - rest).norm());
  return d;
}

double linear_scale(const Mat4& m) {
  return std::cbrt(std::abs(m.topLeftCorner<3, 3>().determinant()));
}

// The skin joints named by --translate, as requested translations.
std::vector<TranslatedBone> requested_bones(const RiggedAsset& asset, const std::vector<int>& bones,
                                            const std::vector<std::string>& names) {
  std::set<int> chosen;
  for (const std::string& name : names) {
    int found = -1;
    for (int b : bones)
      if (asset.nodes[b].name == name) found = b;
    if (found < 0) throw InvalidInput("--translate: no skin joint named " + name);
    chosen.insert(found);
  }
  std::vector<TranslatedBone> out;
  out.reserve(chosen.size());
  for (int b : chosen) out.push_back({b, TranslationReason::Requested});
  return out;
}

// Per node, the clips that translate it beyond the tolerance (in world units of the rest pose).
std::vector<int> translating_clips(const RiggedAsset& asset, const std::vector<bool>& is_bone,
                                   double tolerance) {
  const std::size_t n = asset.nodes.size();
  const std::vector<Mat4> world =
      forward_kinematics(asset, topological_order(asset), rest_state(asset), {});
  std::vector<int> clips(n, 0);
  for (const Clip& c : asset.clips) {
    std::set<int> moved;
    for (const AnimationChannel& ch : c.channels) {
      if (ch.path != ChannelPath::Translation || ch.node < 0 || ch.node >= static_cast<int>(n) ||
          !is_bone[ch.node] || ch.sampler < 0 || ch.sampler >= static_cast<int>(c.samplers.size()))
        continue;
      const Node& node = asset.nodes[ch.node];
      const double unit = node.parent >= 0 ? linear_scale(world[node.parent]) : 1.0;
      if (unit * channel_deviation(c.samplers[ch.sampler], node.translation) > tolerance)
        moved.insert(ch.node);
    }
    for (int b : moved) ++clips[b];
  }
  return clips;
}

// Skin weight carried by each node's subtree.
std::vector<double> subtree_weights(const RiggedAsset& asset, const SkinningData& data) {
  std::vector<double> subtree(asset.nodes.size(), 0.0);
  for (std::size_t i = 0; i < data.slot.size(); ++i)
    if (data.slot[i] >= 0) subtree[data.slot_node[data.slot[i]]] += data.weight[i];
  const std::vector<int> order = topological_order(asset);
  for (auto it = order.rbegin(); it != order.rend(); ++it)
    if (asset.nodes[*it].parent >= 0) subtree[asset.nodes[*it].parent] += subtree[*it];
  return subtree;
}

// Bones without a bone above them.
std::vector<int> skeleton_roots(const RiggedAsset& asset, const std::vector<int>& bones,
                                const std::vector<bool>& is_bone) {
  std::vector<int> roots;
  for (int b : bones) {
    bool root = true;
    for (int p = asset.nodes[b].parent; p >= 0 && root; p = asset.nodes[p].parent)
      root = !is_bone[p];
    if (root) roots.push_back(b);
  }
  return roots;
}

}  // namespace

DegreesOfFreedom degrees_of_freedom(const RiggedAsset& asset, const DegreesOfFreedomOptions& o) {
  DegreesOfFreedom dof;
  const std::vector<int> bones = skin_joint_nodes(asset);
  dof.bones = static_cast<int>(bones.size());
  dof.clips = static_cast<int>(asset.clips.size());
  if (!o.translate || bones.empty()) return dof;
  if (!o.translate_bones.empty()) {
    dof.translated = requested_bones(asset, bones, o.translate_bones);
    return dof;
  }
  std::vector<bool> is_bone(asset.nodes.size(), false);
  for (int b : bones) is_bone[b] = true;
  const SkinningData data = prepare_skinning(asset);
  const std::vector<int> clips = translating_clips(
      asset, is_bone,
      o.clip_translation_tolerance * rest_body_length(asset, data, rest_state(asset)));
  const std::vector<double> subtree = subtree_weights(asset, data);
  const std::vector<int> roots = skeleton_roots(asset, bones, is_bone);
  // The main skeleton is the root whose subtree carries the most weight.
  int main_root = -1;
  for (int r : roots)
    if (main_root < 0 || subtree[r] > subtree[main_root]) main_root = r;
  dof.main_root = main_root;
  for (int b : bones) {
    if (b == main_root) {
      dof.main_root_clips = clips[b];
      continue;
    }
    const bool root = std::find(roots.begin(), roots.end(), b) != roots.end();
    const bool weighted = subtree[b] > 0.0;
    TranslatedBone t{b, TranslationReason::Clips, clips[b], root, weighted};
    if (clips[b] > 0 && !weighted)
      dof.unweighted_moved.push_back(b);
    else if (clips[b] > 0)
      dof.translated.push_back(t);
    else if (root && weighted) {
      t.reason = TranslationReason::DetachedRoot;
      dof.translated.push_back(t);
    }
  }
  std::sort(dof.translated.begin(), dof.translated.end(),
            [](const TranslatedBone& a, const TranslatedBone& b) { return a.node < b.node; });
  return dof;
}

std::vector<std::string> describe(const RiggedAsset& asset, const DegreesOfFreedom& dof) {
  std::vector<std::string> lines;
  lines.push_back(std::to_string(dof.bones) + " joints rotate");
  // Group by what the bones are, with the largest clip count of the group.
  struct Group {
    int count = 0, clips = 0;
    std::vector<std::string> names;
  };
  std::map<std::string, Group> groups;
  for (const TranslatedBone& t : dof.translated) {
    std::string what;
    if (t.reason == TranslationReason::Requested)
      what = "chosen with --translate";
    else if (t.reason == TranslationReason::DetachedRoot)
      what = "separate skeleton roots that carry skin weight, not animated";
    else if (t.root)
      what = "separate skeleton roots moved by translation in the clips (IK controllers)";
    else
      what = "moved by translation in the clips (root motion, stretching)";
    Group& g = groups[what];
    ++g.count;
    g.clips = std::max(g.clips, t.clips);
    g.names.push_back(asset.nodes[t.node].name);
  }
  for (const auto& [key, g] : groups) {
    std::string what = key;
    if (const auto at = what.find(" in the clips"); at != std::string::npos)
      what.replace(at, 13, format(" in %d of %d clips", g.clips, dof.clips));
    std::string line =
        format("%d deforming joint%s %s: %s translation (", g.count, g.count == 1 ? " is" : "s are",
               what.c_str(), g.count == 1 ? "it gets" : "they get");
    for (std::size_t i = 0; i < g.names.size(); ++i) {
      if (i) line += ", ";
      line += g.names[i];
    }
    lines.push_back(line + ")");
  }
  if (dof.main_root >= 0 && dof.main_root_clips > 0)
    lines.push_back("the main skeleton root " + asset.nodes[dof.main_root].name +
                    " is moved by translation in " + std::to_string(dof.main_root_clips) + " of " +
                    std::to_string(dof.clips) +
                    " clips (root motion): the global translation carries it");
  if (!dof.unweighted_moved.empty()) {
    std::string line = std::to_string(dof.unweighted_moved.size()) +
                       " joints moved by translation in the clips carry no skin weight: they only "
                       "rotate (";
    for (std::size_t i = 0; i < dof.unweighted_moved.size(); ++i)
      line += (i ? ", " : "") + asset.nodes[dof.unweighted_moved[i]].name;
    lines.push_back(line + ")");
  }
  if (dof.translated.empty()) lines.push_back("no joint gets a translation");
  return lines;
}

}  // namespace a3syn
