#include "a3syn/pipeline/clip_score.h"

#include <vector>

#include "a3syn/optim/targets_io.h"
#include "a3syn/render/shading.h"
#include "a3syn/rig/posed_mesh.h"

namespace a3syn {

nlohmann::json clip_score(ClipScorer& scorer, const PipelineResult& r, const PreparedScene& job,
                          const std::string& prompt, const PipelineOptions& o) {
  // Stage 1's view, then the views of the last stage-2 round that ran.
  std::vector<nlohmann::json> views;
  const nlohmann::json* last_round = nullptr;
  for (const nlohmann::json& s : r.stages) {
    if (s.contains("view") && s["view"].contains("camera")) {
      nlohmann::json v = s["view"];
      v["stage"] = "stage1";
      views.push_back(v);
    }
    if (s.contains("round") && s.contains("views")) last_round = &s;
  }
  if (last_round)
    for (nlohmann::json v : (*last_round)["views"]) {
      v["stage"] = "stage2_round" + std::to_string((*last_round)["round"].get<int>());
      views.push_back(v);
    }
  const TriangleMesh solved = posed_mesh(*job.asset, rest_state(*job.asset), r.pose);
  std::vector<Image> images;
  images.reserve(views.size());
  for (const nlohmann::json& v : views)
    images.push_back(render_rgb({&solved, job.scene}, camera_from_json(v["camera"], "view camera"),
                                {}, o.supersample));
  const std::vector<double> scores = scorer.score(images, prompt);
  nlohmann::json out = {{"scorer", scorer.describe()}, {"views", nlohmann::json::array()}};
  double sum = 0;
  for (std::size_t k = 0; k < views.size() && k < scores.size(); ++k) {
    out["views"].push_back({{"stage", views[k]["stage"]},
                            {"azimuth_deg", views[k].value("azimuth_deg", 0.0)},
                            {"elevation_deg", views[k].value("elevation_deg", 0.0)},
                            {"score", scores[k]}});
    sum += scores[k];
  }
  out["mean"] = scores.empty() ? nlohmann::json() : nlohmann::json(sum / scores.size());
  return out;
}

}  // namespace a3syn
