#include "a3syn/bench/match_audit.h"

#include <algorithm>
#include <cmath>

#include "a3syn/bench/match_corruption.h"
#include "a3syn/core/median.h"

namespace a3syn {
namespace {

//! Occupancy of the proposal's visible vertex pixels, grown by r pixels: a cheap "is this pixel
//! on the object" for the audit (vertices are dense at the views' scale).
struct Occupancy {
  int w = 0, h = 0;
  std::vector<std::uint8_t> on;
  Occupancy(const VertexPixels& p, int side, int r)
      : w(side), h(side), on(std::size_t(side) * side) {
    for (std::size_t v = 0; v < p.pixel.size(); ++v) {
      if (!p.visible[v]) continue;
      const int cx = static_cast<int>(std::lround(p.pixel[v].x()));
      const int cy = static_cast<int>(std::lround(p.pixel[v].y()));
      for (int y = std::max(0, cy - r); y <= std::min(h - 1, cy + r); ++y)
        for (int x = std::max(0, cx - r); x <= std::min(w - 1, cx + r); ++x)
          if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r)
            on[static_cast<std::size_t>(y) * w + x] = 1;
    }
  }
  bool at(const Vec2& q) const {
    const int x = static_cast<int>(std::lround(q.x())), y = static_cast<int>(std::lround(q.y()));
    return x >= 0 && y >= 0 && x < w && y < h && on[static_cast<std::size_t>(y) * w + x];
  }
};

std::vector<const BoneCluster*> by_bone(const BoneCorrespondence& bc, int bone_count) {
  std::vector<const BoneCluster*> out(static_cast<std::size_t>(bone_count), nullptr);
  for (const BoneCluster& c : bc.clusters) out[static_cast<std::size_t>(c.bone)] = &c;
  return out;
}

}  // namespace

std::vector<BoneAudit> audit_bones(const std::vector<int>& vertex_bone, int bone_count,
                                   const std::vector<int>& partner,
                                   const std::vector<VertexMatch>& found,
                                   const std::vector<VertexMatch>& exact,
                                   const VertexPixels& proposal_vertices,
                                   const std::vector<Vec2>& render_pixels, int side,
                                   const BoneCorrespondenceOptions& options,
                                   const MatchAuditOptions& audit, const BoneJoints2D* skeleton) {
  if (found.empty() || exact.empty()) return {};
  const BoneCorrespondence f =
      bone_correspondence(vertex_bone, bone_count, found, options, {&render_pixels, skeleton});
  // The reference is the exact matches through the bone filter alone: verification is a
  // guard against wrong matches and has nothing to drop there.
  BoneCorrespondenceOptions plain = options;
  plain.verify.inlier_px = 0;
  const BoneCorrespondence e = bone_correspondence(vertex_bone, bone_count, exact, plain);
  const std::vector<const BoneCluster*> fb = by_bone(f, bone_count), eb = by_bone(e, bone_count);
  const int r = std::max(1, static_cast<int>(std::lround(audit.off_object_px * side / 512.0)));
  const Occupancy object(proposal_vertices, side, r);
  std::vector<int> matched(static_cast<std::size_t>(bone_count), 0),
      off(static_cast<std::size_t>(bone_count), 0);
  for (const VertexMatch& m : found) {
    const int b = m.bone >= 0 ? m.bone : vertex_bone[static_cast<std::size_t>(m.vertex)];
    if (b < 0) continue;
    ++matched[static_cast<std::size_t>(b)];
    off[static_cast<std::size_t>(b)] += !object.at(m.pixel);
  }
  std::vector<BoneAudit> out;
  for (int b = 0; b < bone_count; ++b) {
    const BoneCluster* fc = fb[static_cast<std::size_t>(b)];
    const BoneCluster* ec = eb[static_cast<std::size_t>(b)];
    if (!fc || !ec) continue;
    BoneAudit a;
    a.bone = b;
    a.exact = ec->target;
    a.found = fc->target;
    a.error = (a.found - a.exact).norm();
    Vec2 ours = Vec2::Zero();
    for (int v : ec->vertices) ours += render_pixels[static_cast<std::size_t>(v)];
    a.motion = (a.exact - ours / static_cast<double>(ec->vertices.size())).norm();
    a.vertices = static_cast<int>(fc->vertices.size());
    Vec2 theirs = Vec2::Zero();
    int seen = 0;
    for (int v : fc->vertices) {
      a.ours += render_pixels[static_cast<std::size_t>(v)];
      if (proposal_vertices.visible[static_cast<std::size_t>(v)]) {
        theirs += proposal_vertices.pixel[static_cast<std::size_t>(v)];
        ++seen;
      }
    }
    a.ours /= static_cast<double>(std::max<std::size_t>(1, fc->vertices.size()));
    if (seen > 0) {
      a.truth = theirs / static_cast<double>(seen);
      a.fit_error = (a.found - a.truth).norm();
    }
    a.off_object = matched[static_cast<std::size_t>(b)] > 0
                       ? static_cast<double>(off[static_cast<std::size_t>(b)]) /
                             matched[static_cast<std::size_t>(b)]
                       : 0.0;
    const int p = partner.empty() ? -1 : partner[static_cast<std::size_t>(b)];
    if (p >= 0 && eb[static_cast<std::size_t>(p)])
      a.swapped = (a.found - eb[static_cast<std::size_t>(p)]->target).norm() < a.error;
    out.push_back(a);
  }
  return out;
}

AuditingCorrespondence::AuditingCorrespondence(Correspondence& inner,
                                               const std::vector<int>& vertex_bone, int bone_count,
                                               std::vector<std::string> bone_names,
                                               BoneCorrespondenceOptions options,
                                               MatchAuditOptions audit)
    : inner_(inner),
      vertex_bone_(vertex_bone),
      bone_count_(bone_count),
      names_(std::move(bone_names)),
      partner_(left_right_partners(names_)),
      options_(options),
      audit_(audit) {}

void AuditingCorrespondence::audit(const CorrespondenceInput& in,
                                   const std::vector<VertexMatch>& found, int views, int view) {
  if (!in.proposal_vertices || !in.render_pixels || !in.render) return;
  const std::vector<VertexMatch> exact = ids_.match(in);
  const int side = std::max(in.render->width, in.render->height);
  const std::vector<BoneAudit> bones =
      audit_bones(vertex_bone_, bone_count_, partner_, found, exact, *in.proposal_vertices,
                  *in.render_pixels, side, options_, audit_, in.skeleton);
  nlohmann::json list = nlohmann::json::array();
  for (const BoneAudit& a : bones)
    list.push_back({{"bone", names_[static_cast<std::size_t>(a.bone)]},
                    {"exact", {a.exact.x(), a.exact.y()}},
                    {"found", {a.found.x(), a.found.y()}},
                    {"error_px", a.error},
                    {"fit_error_px", a.fit_error},
                    {"ours", {a.ours.x(), a.ours.y()}},
                    {"truth", {a.truth.x(), a.truth.y()}},
                    {"motion_px", a.motion},
                    {"vertices", a.vertices},
                    {"off_object", a.off_object},
                    {"swapped", a.swapped}});
  nlohmann::json v = {
      {"call", calls_}, {"views", views}, {"view", view}, {"side", side}, {"bones", list}};
  v["summary"] = audit_summary(nlohmann::json::array({v}), audit_);
  views_.push_back(v);
}

std::vector<VertexMatch> AuditingCorrespondence::match(const CorrespondenceInput& in) {
  std::vector<VertexMatch> m = inner_.match(in);
  audit(in, m, 1, 0);
  ++calls_;
  return m;
}

std::vector<std::vector<VertexMatch>> AuditingCorrespondence::match_views(
    const std::vector<CorrespondenceInput>& inputs) {
  std::vector<std::vector<VertexMatch>> m = inner_.match_views(inputs);
  for (std::size_t k = 0; k < inputs.size() && k < m.size(); ++k)
    audit(inputs[k], m[k], static_cast<int>(inputs.size()), static_cast<int>(k));
  ++calls_;
  return m;
}

nlohmann::json AuditingCorrespondence::record() const {
  return {{"calls", views_}, {"summary", audit_summary(views_, audit_)}};
}

nlohmann::json audit_summary(const nlohmann::json& views, const MatchAuditOptions& audit) {
  int bones = 0, gross = 0, swapped = 0, off_object = 0;
  double sum = 0, motion = 0;
  std::vector<double> all, fine, fit;
  for (const nlohmann::json& v : views) {
    const double g = audit.gross_px * v.at("side").get<double>() / 512.0;
    for (const nlohmann::json& b : v.at("bones")) {
      const double e = b.at("error_px").get<double>();
      ++bones;
      sum += e;
      motion += b.at("motion_px").get<double>();
      all.push_back(e);
      if (const double f = b.value("fit_error_px", -1.0); f >= 0) fit.push_back(f);
      if (e > g) {
        ++gross;
        swapped += b.at("swapped").get<bool>();
        off_object += b.at("off_object").get<double>() > 0.5;
      } else {
        fine.push_back(e);
      }
    }
  }
  return {{"bones", bones},
          {"gross", gross},
          {"gross_swapped", swapped},
          {"gross_off_object", off_object},
          {"error_px_mean", bones ? sum / bones : 0.0},
          {"error_px_median", upper_median(all)},
          {"fine_error_px_median", upper_median(fine)},
          {"fit_error_px_median", upper_median(fit)},
          {"motion_px_mean", bones ? motion / bones : 0.0}};
}

}  // namespace a3syn
