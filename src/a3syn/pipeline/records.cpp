#include "a3syn/pipeline/records.h"

#include "a3syn/core/errors.h"
#include "a3syn/optim/targets_io.h"

namespace a3syn {
namespace {

nlohmann::json v3(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

Vec3 v3(const nlohmann::json& j, const std::string& what) {
  if (!j.is_array() || j.size() != 3) throw InvalidInput(what + ": expected three numbers");
  return Vec3(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
}

}  // namespace

nlohmann::json to_json(const FitParameters& p) {
  nlohmann::json A = nlohmann::json::array();
  for (const Vec3& a : p.A) A.push_back(v3(a));
  nlohmann::json j = {{"A", A},
                      {"T",
                       {{"translation", v3(p.T.translation)},
                        {"rotation", v3(p.T.rotation)},
                        {"log_scale", p.T.log_scale}}}};
  // Bone translations only where the rig has them: rotation-only records stay as they were.
  if (!p.D.empty()) {
    nlohmann::json D = nlohmann::json::array();
    for (const Vec3& d : p.D) D.push_back(v3(d));
    j["D"] = D;
  }
  return j;
}

FitParameters parameters_from_json(const nlohmann::json& j, const std::string& what) {
  try {
    FitParameters p;
    for (const nlohmann::json& a : j.at("A")) p.A.push_back(v3(a, what));
    const nlohmann::json& T = j.at("T");
    p.T.translation = v3(T.at("translation"), what);
    p.T.rotation = v3(T.at("rotation"), what);
    p.T.log_scale = T.at("log_scale").get<double>();
    if (j.contains("D"))
      for (const nlohmann::json& d : j.at("D")) p.D.push_back(v3(d, what));
    return p;
  } catch (const nlohmann::json::exception& e) {
    throw InvalidInput(what + ": malformed parameters (" + e.what() + ")");
  }
}

nlohmann::json to_json(const LossTerms& t) {
  return {{"total", t.total},
          {"bc", t.bc},
          {"rp", t.rp},
          {"sdf", t.sdf},
          {"sdf_pulling", t.sdf_pulling},
          {"tp", t.tp},
          {"seam", t.seam},
          {"seam_gap", t.seam_gap}};
}

LossTerms terms_from_json(const nlohmann::json& j) {
  LossTerms t;
  t.total = j.value("total", 0.0);
  t.bc = j.value("bc", 0.0);
  t.rp = j.value("rp", 0.0);
  t.sdf = j.value("sdf", 0.0);
  t.sdf_pulling = j.value("sdf_pulling", false);
  t.tp = j.value("tp", 0.0);
  t.seam = j.value("seam", 0.0);
  t.seam_gap = j.value("seam_gap", 0.0);
  return t;
}

nlohmann::json to_json(const std::vector<StepRecord>& log) {
  nlohmann::json out = nlohmann::json::array();
  for (const StepRecord& r : log)
    out.push_back({{"step", r.step}, {"terms", to_json(r.terms)}, {"angles", r.bone_angle_deg}});
  return out;
}

std::vector<StepRecord> log_from_json(const nlohmann::json& j, const std::string& what) {
  std::vector<StepRecord> out;
  try {
    for (const nlohmann::json& r : j) {
      StepRecord s;
      s.step = r.at("step").get<int>();
      s.terms = terms_from_json(r.at("terms"));
      s.bone_angle_deg = r.at("angles").get<std::vector<double>>();
      out.push_back(std::move(s));
    }
  } catch (const nlohmann::json::exception& e) {
    throw InvalidInput(what + ": malformed log (" + e.what() + ")");
  }
  return out;
}

nlohmann::json to_json(const Camera& c) {
  // The targets format's camera (camera_from_json reads it back), and where it stands.
  nlohmann::json j = camera_to_json(c);
  j["position"] = v3(c.position());
  return j;
}

}  // namespace a3syn
