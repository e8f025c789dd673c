#include "a3syn/rig/lbs.h"

#include <map>
#include <string>

#include "a3syn/core/errors.h"
#include "a3syn/rig/forward_kinematics.h"

namespace a3syn {

SkinningData prepare_skinning(const RiggedAsset& asset) {
  SkinningData d;
  std::map<std::pair<int, int>, int> skin_slot;  // (skin, joint index) -> slot
  std::map<int, int> node_slot;                  // rigid node -> slot
  int K = 1;
  for (const Node& n : asset.nodes) {
    if (n.mesh < 0 || n.skin < 0) continue;
    for (const Primitive& p : asset.meshes[n.mesh].primitives) K = std::max(K, p.influences_per_vertex);
  }
  d.influences = K;
  for (std::size_t ni = 0; ni < asset.nodes.size(); ++ni) {
    const Node& node = asset.nodes[ni];
    if (node.mesh < 0) continue;
    if (node.mesh >= static_cast<int>(asset.meshes.size()))
      throw InvalidInput("node " + std::to_string(ni) + " names mesh " + std::to_string(node.mesh) + " that does not exist");
    const Mesh& mesh = asset.meshes[node.mesh];
    SkinningData::Instance inst;
    inst.node = static_cast<int>(ni);
    inst.mesh = node.mesh;
    inst.skin = node.skin;
    inst.first_vertex = d.bind_positions.size();
    d.triangle_offset.push_back(static_cast<int>(d.triangles.size()));
    const Skin* skin = node.skin >= 0 ? &asset.skins.at(node.skin) : nullptr;
    std::size_t target_count = 0;
    for (const Primitive& p : mesh.primitives) target_count = std::max(target_count, p.targets.size());
    inst.morph_deltas.assign(target_count, {});
    for (const Primitive& p : mesh.primitives) {
      const std::size_t base = d.bind_positions.size();
      const std::size_t nv = p.positions.size();
      for (const Vec3i& t : p.triangles) {
        d.triangles.push_back(t + Vec3i::Constant(static_cast<int>(base)));
        d.triangle_material.push_back(p.material);
      }
      const int tc = p.material >= 0 && p.material < static_cast<int>(asset.materials.size())
                         ? asset.materials[p.material].base_color_texcoord
                         : 0;
      for (std::size_t v = 0; v < nv; ++v) {
        d.bind_positions.push_back(p.positions[v]);
        d.uvs.push_back(tc < static_cast<int>(p.texcoords.size()) ? p.texcoords[tc][v] : Vec2::Zero());
      }
      for (std::size_t t = 0; t < target_count; ++t) {
        auto& deltas = inst.morph_deltas[t];
        if (t < p.targets.size() && !p.targets[t].positions.empty())
          deltas.insert(deltas.end(), p.targets[t].positions.begin(), p.targets[t].positions.end());
        else
          deltas.resize(deltas.size() + nv, Vec3::Zero());
      }
      for (std::size_t v = 0; v < nv; ++v) {
        int slots[64];
        double ws[64];
        int count = 0;
        double sum = 0.0;
        if (skin && p.influences_per_vertex > 0) {
          for (int k = 0; k < p.influences_per_vertex; ++k) {
            const double w = p.weights[v * p.influences_per_vertex + k];
            if (!(w > 0.0)) continue;
            const int j = p.joints[v * p.influences_per_vertex + k];
            if (j < 0 || j >= static_cast<int>(skin->joints.size()))
              throw InvalidInput("mesh " + std::to_string(node.mesh) + " (" + mesh.name + ") vertex " +
                                 std::to_string(v) + " names joint " + std::to_string(j) + " but skin " +
                                 std::to_string(node.skin) + " has " + std::to_string(skin->joints.size()) + " joints");
            auto [it, fresh] = skin_slot.try_emplace({node.skin, j}, static_cast<int>(d.slot_node.size()));
            if (fresh) {
              d.slot_node.push_back(skin->joints[j]);
              d.slot_inverse_bind.push_back(skin->inverse_bind[j]);
            }
            if (count < 64) {
              slots[count] = it->second;
              ws[count++] = w;
              sum += w;
            }
          }
        }
        if (!skin) {
          auto [it, fresh] = node_slot.try_emplace(inst.node, static_cast<int>(d.slot_node.size()));
          if (fresh) {
            d.slot_node.push_back(inst.node);
            d.slot_inverse_bind.push_back(Mat4::Identity());
          }
          slots[0] = it->second;
          ws[0] = 1.0;
          count = 1;
          sum = 1.0;
        } else if (count == 0 || !(sum > 0.0)) {
          // No influence: keep the bind position (slot -1 = identity).
          count = 0;
        }
        for (int k = 0; k < K; ++k) {
          d.slot.push_back(k < count ? slots[k] : -1);
          d.weight.push_back(k < count ? ws[k] / sum : 0.0);
        }
      }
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
    if (inst.node < static_cast<int>(state.morph_weights.size()) && !state.morph_weights[inst.node].empty())
      w = &state.morph_weights[inst.node];
    else if (!asset.nodes[inst.node].weights.empty())
      w = &asset.nodes[inst.node].weights;
    else
      w = &asset.meshes[inst.mesh].default_weights;
    for (std::size_t t = 0; t < inst.morph_deltas.size() && t < w->size(); ++t) {
      const double wt = (*w)[t];
      if (wt == 0.0) continue;
      const auto& deltas = inst.morph_deltas[t];
      for (std::size_t v = 0; v < inst.vertex_count; ++v) out[inst.first_vertex + v] += wt * deltas[v];
    }
  }
  return out;
}

std::vector<Mat4> slot_matrices(const SkinningData& data, const std::vector<Mat4>& world) {
  std::vector<Mat4> m(data.slot_node.size());
  for (std::size_t s = 0; s < m.size(); ++s) m[s] = world[data.slot_node[s]] * data.slot_inverse_bind[s];
  return m;
}

void lbs(const SkinningData& data, const std::vector<Mat4>& slots, const std::vector<Vec3>& positions,
         std::vector<Vec3>& out) {
  const std::size_t nv = positions.size();
  const int K = data.influences;
  out.resize(nv);
  // Row-major 3x4 copies of the slot matrices and plain loops over raw doubles: a third
  // faster than blending Eigen 3x4 blocks (bench/skinning_bench.cpp, BM_LbsShibaInu).
  std::vector<double> m(slots.size() * 12);
  for (std::size_t s = 0; s < slots.size(); ++s)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) m[s * 12 + r * 4 + c] = slots[s](r, c);
  const int* slot = data.slot.data();
  const double* weight = data.weight.data();
  for (std::size_t v = 0; v < nv; ++v) {
    const int* sv = slot + v * K;
    const double* wv = weight + v * K;
    const Vec3& p = positions[v];
    if (sv[0] < 0) {
      out[v] = p;
      continue;
    }
    // Influences are packed: the first slot of -1 ends the row.
    double B[12];
    const double* M0 = &m[static_cast<std::size_t>(sv[0]) * 12];
    for (int i = 0; i < 12; ++i) B[i] = wv[0] * M0[i];
    for (int k = 1; k < K && sv[k] >= 0; ++k) {
      const double* M = &m[static_cast<std::size_t>(sv[k]) * 12];
      const double w = wv[k];
      for (int i = 0; i < 12; ++i) B[i] += w * M[i];
    }
    const double x = p.x(), y = p.y(), z = p.z();
    out[v] = Vec3(B[0] * x + B[1] * y + B[2] * z + B[3], B[4] * x + B[5] * y + B[6] * z + B[7],
                  B[8] * x + B[9] * y + B[10] * z + B[11]);
  }
}

std::vector<Vec3> skin_asset(const RiggedAsset& asset, const SkinningData& data,
                             const std::vector<int>& order, const RigState& state, const Pose& pose) {
  const std::vector<Mat4> world = forward_kinematics(asset, order, state, pose.rotations);
  std::vector<Vec3> out;
  lbs(data, slot_matrices(data, world), morphed_positions(asset, data, state), out);
  const Mat4 G = pose.global.matrix();
  if (!G.isIdentity(0.0))
    for (Vec3& v : out) v = G.topLeftCorner<3, 3>() * v + G.topRightCorner<3, 1>();
  return out;
}

}  // namespace a3syn
