#pragma once
// Correspondence-level diagnosis of a feature matcher (docs/benchmark.md): in the cases bench
// the oracle knows every vertex's pixel, so each view's per-bone targets u*_b from the
// matcher can be compared with the targets the exact matches of the same view give. The
// joint error says that a run went wrong; this says which bones were matched where.
#include <string>
#include <vector>

#include "a3syn/corr/bone_correspondence.h"
#include "a3syn/pipeline/correspondence.h"

namespace a3syn {

//! One bone of one view.
struct BoneAudit {
  int bone = -1;
  Vec2 exact = Vec2::Zero();  //!< u*_b from the exact matches
  Vec2 found = Vec2::Zero();  //!< u*_b from the matcher
  double error = 0;           //!< |found - exact|, pixels
  //! |found - the mean proposal pixel of the matcher's own surviving vertices (those visible
  //! in the proposal)|: the error the fit sees, since it moves those vertices' mean projection
  //! to found; error also counts the two filters keeping different vertices of a large bone.
  //! -1 when none of them is visible in the proposal.
  double fit_error = -1;
  //! The matcher's surviving vertices: their mean pixel in our render and, when fit_error is
  //! set, in the proposal (found - truth against ours - truth: whether the matches stick).
  Vec2 ours = Vec2::Zero();
  Vec2 truth = Vec2::Zero();
  //! |exact - our render's mean pixel of the same vertices|: how far the bone must move.
  double motion = 0;
  int vertices = 0;  //!< matcher's surviving vertices of the bone
  //! Fraction of the bone's matches (before the bone filter) that lie off the proposal's
  //! object: farther than off_object_px from every visible vertex pixel of the proposal.
  double off_object = 0;
  //! The found target is nearer the left/right partner's exact target than its own.
  bool swapped = false;
};

struct MatchAuditOptions {
  double gross_px = 20;      //!< at 512 px (scaled by the image side): a gross mismatch
  double off_object_px = 6;  //!< at 512 px
};

//! The bones that both the matcher's and the exact matches keep (after the bone filter of
//! options), in increasing bone order.
//! \param partner #B left/right counterpart per bone (-1 none; left_right_partners)
//! \param proposal_vertices the proposal's exact vertex pixels (visibility included)
//! \param render_pixels #V our render's vertex pixels  \param side the image's side
//! \param skeleton our render's joints, for options.verify's joint check
std::vector<BoneAudit> audit_bones(
    const std::vector<int>& vertex_bone, int bone_count, const std::vector<int>& partner,
    const std::vector<VertexMatch>& found, const std::vector<VertexMatch>& exact,
    const VertexPixels& proposal_vertices, const std::vector<Vec2>& render_pixels, int side,
    const BoneCorrespondenceOptions& options, const MatchAuditOptions& audit = {},
    const BoneJoints2D* skeleton = nullptr);

//! Wraps a matcher; every call also matches exactly (ids) and keeps the audit of each view.
//! The pipeline runs on the inner matcher's matches, unchanged.
class AuditingCorrespondence : public Correspondence {
 public:
  //! Keeps references to inner and the vectors.
  AuditingCorrespondence(Correspondence& inner, const std::vector<int>& vertex_bone, int bone_count,
                         std::vector<std::string> bone_names, BoneCorrespondenceOptions options,
                         MatchAuditOptions audit = {});
  std::string name() const override { return inner_.name(); }
  std::vector<VertexMatch> match(const CorrespondenceInput& input) override;
  std::vector<std::vector<VertexMatch>> match_views(
      const std::vector<CorrespondenceInput>& inputs) override;
  //! {"calls": [{"call", "views", "view", "side", "bones": [...], "summary": {...}}],
  //!  "summary": {...}}; a call of several views is a stage-2 round's.
  nlohmann::json record() const;

 private:
  void audit(const CorrespondenceInput& input, const std::vector<VertexMatch>& found, int views,
             int view);
  Correspondence& inner_;
  const std::vector<int>& vertex_bone_;
  int bone_count_;
  std::vector<std::string> names_;
  std::vector<int> partner_;
  BoneCorrespondenceOptions options_;
  MatchAuditOptions audit_;
  IdsCorrespondence ids_;
  int calls_ = 0;
  nlohmann::json views_ = nlohmann::json::array();
};

//! Counts of a list of view audits' bones: bones, gross (error above gross_px at 512),
//! swapped among the gross, mostly off-object (> half) among the gross, mean and median error,
//! median error of the others (the bias), median fit error (of the bones that have one), mean
//! motion.
nlohmann::json audit_summary(const nlohmann::json& views, const MatchAuditOptions& audit = {});

}  // namespace a3syn
