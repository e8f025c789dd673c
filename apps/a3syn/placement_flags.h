#pragma once
// --size METRES --yaw DEG --at X,Y,Z: how every command that puts an object somewhere places it
// (pose, demo, render, fit), one vocabulary and one reading (issue 11 item 3).
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "a3syn/asset/triangle_mesh.h"
#include "a3syn/pipeline/placement.h"

namespace a3syn::cli {

struct PlacementFlags {
  std::string at;              //!< "X,Y,Z" as given (empty = not given)
  std::optional<double> size;  //!< longest side in metres
  std::optional<double> yaw;   //!< degrees about +Y
  double default_yaw = 0.0;    //!< when --yaw is not given
  std::string default_at;      //!< when --at is not given (empty = the command's own)

  //! Whether any of the three was given on the command line.
  bool given() const { return !at.empty() || size || yaw; }
};

//! Registers the three flags on cmd; `at_help` says what the point is for this command.
void add_placement_flags(CLI::App& cmd, PlacementFlags& f, const std::string& at_help);

//! --at (or default_at) as a point; none when neither is set. InvalidInput naming --at.
std::optional<Vec3> placement_location(const PlacementFlags& f);

//! The placement of an object whose rest world vertices are `rest`: bottom centre at --at (or
//! `fallback` when no point is set), turned by --yaw, longest side --size metres.
Similarity placement_from_flags(const PlacementFlags& f, const std::vector<Vec3>& rest,
                                const Vec3& fallback = Vec3::Zero());

//! Prints (unless --quiet) and returns the size warning for an object placed beside a scene.
std::optional<std::string> warn_size_mismatch(const std::vector<Vec3>& placed,
                                              const std::vector<Vec3>& scene);

}  // namespace a3syn::cli
