#include "a3syn/rig/lbs.h"

#include <algorithm>
#include <map>
#include <string>

#include "a3syn/core/errors.h"
#include "a3syn/rig/forward_kinematics.h"

namespace a3syn {

namespace {

//! Slots are shared across instances: one per (skin, joint index) and one per rigid mesh node.
struct SlotTable {
  SkinningData& d;
  std::map<std::pair<int, int>, int> skin_slot;  // (skin, joint index) -> slot
  std::map<int, int> node_slot;                  // rigid node -> slot

  int skin_joint(const Skin& skin, int skin_index, int j) {
    auto [it, fresh] = skin_slot.try_emplace({skin_index, j}, static_cast<int>(d.slot_node.size()));
    if (fresh) {
      d.slot_node.push_back(skin.joints[j]);
      d.slot_inverse_bind.push_back(skin.inverse_bind[j]);
    }
    return it->second;
  }
  int rigid(int node) {
    auto [it, fresh] = node_slot.try_emplace(node, static_cast<int>(d.slot_node.size()));
    if (fresh) {
      d.slot_node.push_back(node);
      d.slot_inverse_bind.push_back(Mat4::Identity());
    }
    return it->second;
  }
};

//! Triangles (global indices), their materials, bind positions and base-colour texcoords.
void append_geometry(SkinningData& d, const RiggedAsset& asset, const Primitive& p) {
  const std::size_t base = d.bind_positions.size();
  for (const Vec3i& t : p.triangles) {
    d.triangles.push_back(t + Vec3i::Constant(static_cast<int>(base)));
    d.triangle_material.push_back(p.material);
  }
  const int tc = p.material >= 0 && p.material < static_cast<int>(asset.materials.size())
                     ? asset.materials[p.material].base_color_texcoord
                     : 0;
  for (std::size_t v = 0; v < p.positions.size(); ++v) {
    d.bind_positions.push_back(p.positions[v]);
    d.uvs.push_back(tc < static_cast<int>(p.texcoords.size()) ? p.texcoords[tc][v] : Vec2::Zero());
  }
}

//! The primitive's morph deltas appended to each of the instance's targets (zero where the
//! primitive has fewer targets than its mesh).
void append_morphs(SkinningData::Instance& inst, const Primitive& p) {
  const std::size_t nv = p.positions.size();
  for (std::size_t t = 0; t < inst.morph_deltas.size(); ++t) {
    auto& deltas = inst.morph_deltas[t];
    if (t < p.targets.size() && !p.targets[t].positions.empty())
      deltas.insert(deltas.end(), p.targets[t].positions.begin(), p.targets[t].positions.end());
    else
      deltas.resize(deltas.size() + nv, Vec3::Zero());
  }
}

//! One row of K slots and normalised weights per vertex of the primitive.
void append_weights(SlotTable& slots, const RiggedAsset& asset, const SkinningData::Instance& inst,
                    const Primitive& p) {
  SkinningData& d = slots.d;
  const int K = d.influences;
  const Skin* skin = inst.skin >= 0 ? &asset.skins.at(inst.skin) : nullptr;
  for (std::size_t v = 0; v < p.positions.size(); ++v) {
    int row[64];
    double ws[64];
    int count = 0;
    double sum = 0.0;
    if (skin && p.influences_per_vertex > 0) {
      for (int k = 0; k < p.influences_per_vertex; ++k) {
        const double w = p.weights[v * p.influences_per_vertex + k];
        if (!(w > 0.0)) continue;
        const int j = p.joints[v * p.influences_per_vertex + k];
        if (j < 0 || j >= static_cast<int>(skin->joints.size()))
          throw InvalidInput("mesh " + std::to_string(inst.mesh) + " (" +
                             asset.meshes[inst.mesh].name + ") vertex " + std::to_string(v) +
                             " names joint " + std::to_string(j) + " but skin " +
                             std::to_string(inst.skin) + " has " +
                             std::to_string(skin->joints.size()) + " joints");
        const int slot = slots.skin_joint(*skin, inst.skin, j);
        if (count < 64) {
          row[count] = slot;
          ws[count++] = w;
          sum += w;
        }
      }
    }
    if (!skin) {
      row[0] = slots.rigid(inst.node);
      ws[0] = 1.0;
      count = 1;
      sum = 1.0;
    } else if (count == 0 || !(sum > 0.0)) {
      // No influence: keep the bind position (slot -1 = identity).
      count = 0;
    }
    for (int k = 0; k < K; ++k) {
      d.slot.push_back(k < count ? row[k] : -1);
      d.weight.push_back(k < count ? ws[k] / sum : 0.0);
    }
  }
}

}  // namespace

SkinningData prepare_skinning(const RiggedAsset& asset) {
  SkinningData d;
  SlotTable slots{d, {}, {}};
  int K = 1;
  for (const Node& n : asset.nodes) {
    if (n.mesh < 0 || n.skin < 0) continue;
    for (const Primitive& p : asset.meshes[n.mesh].primitives)
      K = std::max(K, p.influences_per_vertex);
  }
  d.influences = K;
  for (std::size_t ni = 0; ni < asset.nodes.size(); ++ni) {
    const Node& node = asset.nodes[ni];
    if (node.mesh < 0) continue;
    if (node.mesh >= static_cast<int>(asset.meshes.size()))
      throw InvalidInput("node " + std::to_string(ni) + " names mesh " + std::to_string(node.mesh) +
                         " that does not exist");
    const Mesh& mesh = asset.meshes[node.mesh];
    SkinningData::Instance inst;
    inst.node = static_cast<int>(ni);
    inst.mesh = node.mesh;
    inst.skin = node.skin;
    inst.first_vertex = d.bind_positions.size();
    d.triangle_offset.push_back(static_cast<int>(d.triangles.size()));
    inst.morph_deltas.assign(morph_target_count(mesh), {});
    for (const Primitive& p : mesh.primitives) {
      append_weights(slots, asset, inst, p);
      append_morphs(inst, p);
      append_geometry(d, asset, p);
    }
    inst.vertex_count = d.bind_positions.size() - inst.first_vertex;
    d.instances.push_back(std::move(inst));
  }
  return d;
}

std::vector<Vec3> morphed_positions(const RiggedAsset& asset, const SkinningData& data,
                                    const RigState& state) {
  std::vector<Vec3> out = data.bind_positions;
  for (const auto& inst : data.instances) {
    if (inst.morph_deltas.empty()) continue;
    const std::vector<double>* w = nullptr;
    if (inst.node < static_cast<int>(state.morph_weights.size()) &&
        !state.morph_weights[inst.node].empty())
      w = &state.morph_weights[inst.node];
    else if (!asset.nodes[inst.node].weights.empty())
      w = &asset.nodes[inst.node].weights;
    else
      w = &asset.meshes[inst.mesh].default_weights;
    for (std::size_t t = 0; t < inst.morph_deltas.size() && t < w->size(); ++t) {
      const double wt = (*w)[t];
      if (wt == 0.0) continue;
      const auto& deltas = inst.morph_deltas[t];
      for (std::size_t v = 0; v < inst.vertex_count; ++v)
        out[inst.first_vertex + v] += wt * deltas[v];
    }
  }
  return out;
}

SkinInfluences skin_influences(const SkinningData& data, const std::vector<Vec3>& positions) {
  const std::size_t nv = data.vertex_count();
  if (positions.size() != nv)
    throw InvalidInput("skinning: " + std::to_string(positions.size()) + " positions for " +
                       std::to_string(nv) + " vertices");
  const int K = data.influences;
  SkinInfluences in;
  in.positions = positions;
  in.begin.assign(nv + 1, 0);
  for (std::size_t v = 0; v < nv; ++v) {
    const Vec4 p(positions[v].x(), positions[v].y(), positions[v].z(), 1.0);
    for (int k = 0; k < K; ++k) {
      const int s = data.slot[v * K + k];
      const double w = data.weight[v * K + k];
      if (s < 0 || !(w > 0.0)) continue;
      in.slot.push_back(s);
      in.q.push_back(w * p);
    }
    in.begin[v + 1] = static_cast<int>(in.slot.size());
  }
  return in;
}

void lbs(const SkinInfluences& in, const std::vector<Mat34>& slots, std::vector<Vec3>& out) {
  const std::size_t nv = in.vertex_count();
  out.resize(nv);
  for (std::size_t v = 0; v < nv; ++v) out[v] = lbs_vertex(in, slots.data(), static_cast<int>(v));
}

void slot_matrices(const SkinningData& data, const std::vector<Mat34>& world, const Mat34* G,
                   std::vector<Mat34>& slots) {
  const auto& sn = data.slot_node;
  const auto& ib = data.slot_inverse_bind;
  slots.resize(sn.size());
  for (std::size_t s = 0; s < sn.size(); ++s)
    slots[s].noalias() = (G ? affine_mul(*G, world[sn[s]]) : world[sn[s]]) * ib[s];
}

void slot_matrices_vjp(const SkinningData& data, const std::vector<Mat34>& slot_bar,
                       std::vector<Mat34>& world_bar) {
  // S_s = W_n * IB_s with W's top three rows (IB a full 4x4): W_bar_n += S_bar_s * IB_s^T.
  const auto& sn = data.slot_node;
  const auto& ib = data.slot_inverse_bind;
  for (std::size_t s = 0; s < sn.size(); ++s)
    world_bar[sn[s]].noalias() += slot_bar[s] * ib[s].transpose();
}

std::vector<Mat4> slot_matrices(const SkinningData& data, const std::vector<Mat4>& world) {
  std::vector<Mat4> m(data.slot_node.size());
  for (std::size_t s = 0; s < m.size(); ++s)
    m[s] = world[data.slot_node[s]] * data.slot_inverse_bind[s];
  return m;
}

void lbs(const SkinningData& data, const std::vector<Mat4>& slots,
         const std::vector<Vec3>& positions, std::vector<Vec3>& out) {
  std::vector<Mat34> s(slots.size());
  for (std::size_t i = 0; i < slots.size(); ++i) s[i] = slots[i].topRows<3>();
  lbs(skin_influences(data, positions), s, out);
}

std::vector<Vec3> skin_asset(const RiggedAsset& asset, const SkinningData& data,
                             const std::vector<int>& order, const RigState& state,
                             const Pose& pose) {
  std::vector<int> identity;
  const NodeArticulation art =
      node_order_articulation(asset.nodes.size(), pose.rotations, pose.translations, identity);
  KinematicTree tree = kinematic_tree(asset, state);
  tree.order = order;
  std::vector<Mat34> local, world, slots;
  forward_kinematics(tree, art, local, world);
  const Mat4 G4 = pose.global.matrix();
  const bool placed = !G4.isIdentity(0.0);
  const Mat34 G = G4.topRows<3>();
  slot_matrices(data, world, placed ? &G : nullptr, slots);
  const bool morphs =
      std::any_of(data.instances.begin(), data.instances.end(),
                  [](const SkinningData::Instance& i) { return !i.morph_deltas.empty(); });
  const SkinInfluences in =
      skin_influences(data, morphs ? morphed_positions(asset, data, state) : data.bind_positions);
  std::vector<Vec3> out;
  lbs(in, slots, out);
  // Vertices without influence keep their bind position, which the placement still moves.
  if (placed)
    for (std::size_t v = 0; v < out.size(); ++v)
      if (in.begin[v] == in.begin[v + 1]) out[v] = G.leftCols<3>() * out[v] + G.col(3);
  return out;
}

}  // namespace a3syn
