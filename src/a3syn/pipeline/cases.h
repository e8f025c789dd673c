#pragma once
// Benchmark cases files (a3syn-cases/1, DESIGN.md 7). The solver's reader returns what a user
// gives (object, scene, prompt, location, initial drop) and never the target; the target has
// its own reader, for the oracle proposal source and for rendering references.
#include <filesystem>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "a3syn/rig/pose.h"

namespace a3syn {

struct CaseInputs {
  std::string id;
  std::filesystem::path object;  //!< root / the case's path
  std::filesystem::path scene;
  std::string prompt;
  Vec3 location = Vec3::Zero();
  Similarity initial;  //!< translation + R_y(yaw) * scale * x of the rest pose
};

struct CaseTarget {
  std::string clip;
  double time = 0;
  Similarity placement;
};

//! The case `id` of a cases file, paths made relative to root. InvalidInput naming the file,
//! the case and the field for anything malformed, and listing the ids for an unknown one.
CaseInputs read_case(const std::filesystem::path& cases_file, const std::filesystem::path& root,
                     const std::string& id);

//! The case's target pose (clip, time, placement). Only reference renderers read this.
CaseTarget read_case_target(const std::filesystem::path& cases_file, const std::string& id);

//! The same from a cases file's parsed JSON (cases_file only names it in messages).
CaseInputs case_from_json(const nlohmann::json& cases, const std::filesystem::path& cases_file,
                          const std::filesystem::path& root, const std::string& id);
CaseTarget case_target_from_json(const nlohmann::json& cases,
                                 const std::filesystem::path& cases_file, const std::string& id);

}  // namespace a3syn
