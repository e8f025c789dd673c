#pragma once
// The differentiable forward chain of a fit: FK -> LBS -> similarity, each with its
// vector-Jacobian product, written out by hand (no autodiff framework: the chain is four
// fixed stages and the hand-written adjoints keep one step in the tens of microseconds).
// The FK and LBS kernels are rig's (rig/forward_kinematics.h, rig/lbs.h); this file maps
// the fit's parameters onto them and adds the similarity.
//
// The similarity G = [e^s R(r) | t] is folded into the per-slot skinning matrices,
// S_s = G * world(node_s) * inverseBind_s, so a posed vertex is y_v = sum_k S_{s_vk} q_vk
// with the per-vertex constants q_vk = w_vk [p_v; 1] precomputed once (p_v = morphed bind
// position of the rig state). The backward pass runs the same way round: vertex adjoints
// -> slot adjoints (per-slot sums) -> node adjoints -> bone rotations and similarity.
#include <span>
#include <vector>

#include "a3syn/optim/parameters.h"
#include "a3syn/rig/degrees_of_freedom.h"
#include "a3syn/rig/lbs.h"

namespace a3syn {

//! Everything about an asset that stays fixed during a fit. Bones are the skin joint nodes
//! (rig/posed_asset.h skin_joint_nodes order).
class Articulation {
 public:
  //! Rotations only (the paper's degrees of freedom).
  //! \param state rest state or a clip state the articulation sits on
  Articulation(const RiggedAsset& asset, const RigState& state);
  //! Rotations for every bone and translations for dof.translated.
  Articulation(const RiggedAsset& asset, const RigState& state, const DegreesOfFreedom& dof);

  //! Bones with a translation (#M, ascending bone index) and, per node, its index or -1.
  int translated_count() const { return static_cast<int>(translated_bone_.size()); }
  const std::vector<int>& translated_bone() const { return translated_bone_; }
  const std::vector<int>& node_translation() const { return node_translation_; }
  //! #M local units (parent's frame) of one rest body length: d_local = unit * D.
  const std::vector<double>& translation_unit() const { return translation_unit_; }
  //! Largest extent of the posed vertices at zero articulation, no similarity.
  double body_length() const { return body_length_; }
  //! Length of the flat parameter vector.
  int parameter_count() const { return packed_size(bone_count(), translated_count()); }

  //! Seams (ours, for translated parts): per vertex shared by two bones of different
  //! skeletons (top bones) that different translated bones move, the drag of the blend,
  //! min(w_a, w_b) (y_a - y_b) with y_a the vertex under bone a alone, against its value at
  //! zero articulation. LBS hides a detached part only while that drag stays small, so its
  //! largest value is the seam gap. e_a, e_b: min(w) IB [p; 1] per node, so the gap is
  //! W_a e_a - W_b e_b - rest_offset; weight 1 / #seams.
  struct Seam {
    int node_a = -1, node_b = -1;
    Vec4 e_a, e_b;
    Vec3 rest_offset = Vec3::Zero();
    double weight = 0.0;
  };
  const std::vector<Seam>& seams() const { return seams_; }

  int bone_count() const { return static_cast<int>(bone_node_.size()); }
  std::size_t vertex_count() const { return influences_.vertex_count(); }
  std::size_t node_count() const { return tree_.node_count(); }

  const std::vector<int>& bone_node() const { return bone_node_; }  //!< #B node index
  const std::vector<int>& bone_level() const {
    return bone_level_;
  }  //!< #B depth among bones, root 0
  const std::vector<std::string>& bone_name() const { return bone_name_; }
  const std::vector<int>& node_bone() const { return node_bone_; }  //!< #nodes bone or -1
  //! #V bone of each vertex's largest skin weight, -1 when that influence is not a bone
  //! (a mesh riding a plain node) or the vertex has no influence.
  const std::vector<int>& vertex_bone() const { return vertex_bone_; }
  const SkinningData& skinning() const { return skinning_; }
  const SkinInfluences& influences() const { return influences_; }
  const KinematicTree& tree() const { return tree_; }
  const std::vector<Vec3>& positions() const {
    return influences_.positions;
  }  //!< #V morphed bind positions

  // Read by the chain functions below.
  const std::vector<int>& order() const { return tree_.order; }
  const std::vector<int>& parent() const { return tree_.parent; }
  const std::vector<Mat34>& local_fixed_left() const {
    return tree_.left;
  }  //!< #nodes [T*R | t] part
  const std::vector<Mat3>& local_fixed_right() const { return tree_.right; }  //!< #nodes S part
  const std::vector<int>& slot_node() const { return skinning_.slot_node; }
  const std::vector<Mat4>& slot_inverse_bind() const { return skinning_.slot_inverse_bind; }
  const std::vector<int>& influence_begin() const { return influences_.begin; }  //!< #V+1 (CSR)
  const std::vector<int>& influence_slot() const { return influences_.slot; }
  const std::vector<Vec4>& influence_q() const { return influences_.q; }  //!< w_vk [p_v; 1]

 private:
  SkinningData skinning_;
  SkinInfluences influences_;
  KinematicTree tree_;
  std::vector<int> bone_node_, bone_level_, node_bone_, vertex_bone_;
  std::vector<std::string> bone_name_;
  std::vector<int> translated_bone_, node_translation_;
  std::vector<double> translation_unit_;
  double body_length_ = 1.0;
  std::vector<Seam> seams_;
  void setup_translations(const RiggedAsset& asset, const RigState& state,
                          const DegreesOfFreedom& dof);
};

//! unpack / rest_parameters / parameter_groups with the model's bone and translation counts.
FitParameters unpack(const VecX& x, const Articulation& model);
FitParameters rest_parameters(const Articulation& model, const Similarity& T);
std::vector<ParameterGroup> parameter_groups(const Articulation& model,
                                             const LearningRates& rates = {});

//! Intermediate values of one forward pass, kept for the backward pass.
struct ChainState {
  std::vector<Mat34> local;          //!< #nodes local matrices with the articulation
  std::vector<Mat34> world;          //!< #nodes world matrices (top three rows), no similarity
  std::vector<Mat34> slot;           //!< #S similarity * world(node) * inverse bind
  std::vector<Vec3> offset;          //!< #M bone translations in local units
  Mat34 global = Mat34::Identity();  //!< [e^s R(r) | t]
  Mat3 global_rotation = Mat3::Identity();  //!< R(r)
  double global_scale = 1.0;                //!< e^s
  std::vector<Vec3> y;                      //!< #V posed world vertices (when requested)
};

//! FK and slot matrices for parameters p (A in bone order).
void chain_forward_matrices(const Articulation& model, const FitParameters& p, ChainState& state);

//! Posed vertices y (#V) from the slot matrices; the LBS of every vertex.
void chain_forward_vertices(const Articulation& model, ChainState& state);

//! y_v for one vertex (the step poses the visible vertices one by one).
inline Vec3 posed_vertex(const Articulation& m, const ChainState& st, int v) {
  return lbs_vertex(m.influences(), st.slot.data(), v);
}

//! LBS adjoint: slot_bar[s] += sum_k ybar * q_vk^T over the given vertices.
//! \param vertices indices; \param ybar one adjoint per listed vertex
void lbs_vjp(const Articulation& model, std::span<const int> vertices, std::span<const Vec3> ybar,
             std::vector<Mat34>& slot_bar);

//! Adjoint of one vertex, added into slot_bar.
void lbs_vjp_vertex(const Articulation& model, int v, const Vec3& ybar,
                    std::vector<Mat34>& slot_bar);

//! Adjoint of the node world matrices (with the similarity applied) into the flat gradient:
//! grad += d/dx of sum_n <world_bar_n, G * world_n> where world_bar_n is 3x4.
//! Used for slot adjoints (via slot_vjp) and for joint-position losses.
//! \param world_bar optional adjoints of state.world (no similarity), #nodes
void world_vjp(const Articulation& model, const FitParameters& p, const ChainState& state,
               std::vector<Mat34>& world_bar_with_global, VecX& grad,
               const std::vector<Mat34>* world_bar = nullptr);

//! Slot adjoints -> flat gradient (FK and similarity VJPs), grad has packed_size entries
//! and is added to.
void slot_vjp(const Articulation& model, const FitParameters& p, const ChainState& state,
              const std::vector<Mat34>& slot_bar, VecX& grad,
              const std::vector<Mat34>* world_bar = nullptr);

//! World positions (similarity applied) of every bone's joint, #B.
std::vector<Vec3> bone_positions(const Articulation& model, const ChainState& state);

}  // namespace a3syn
