#include "placement_flags.h"

#include "a3syn/core/format.h"
#include "cli_util.h"

namespace a3syn::cli {

void add_placement_flags(CLI::App& cmd, PlacementFlags& f, const std::string& at_help) {
  cmd.add_option(
      "--at", f.at,
      "X,Y,Z " + at_help + (f.default_at.empty() ? std::string() : " [" + f.default_at + "]"));
  cmd.add_option("--size", f.size, "the object's longest side in metres (default: its own size)")
      ->check(finite_in(1e-6, 1e6));
  cmd.add_option("--yaw", f.yaw, format("turn about +Y in degrees [%g]", f.default_yaw))
      ->check(finite_in(-36000, 36000));
}

std::optional<Vec3> placement_location(const PlacementFlags& f) {
  const std::string& text = f.at.empty() ? f.default_at : f.at;
  if (text.empty()) return std::nullopt;
  const std::vector<double> p = parse_numbers(text, 3, "--at");
  return Vec3(p[0], p[1], p[2]);
}

Similarity placement_from_flags(const PlacementFlags& f, const std::vector<Vec3>& rest,
                                const Vec3& fallback) {
  PlacementOptions po;
  po.location = placement_location(f).value_or(fallback);
  po.size = f.size;
  po.yaw_deg = f.yaw.value_or(f.default_yaw);
  return place_object(rest, po);
}

std::optional<std::string> warn_size_mismatch(const std::vector<Vec3>& placed,
                                              const std::vector<Vec3>& scene) {
  std::optional<std::string> w = size_mismatch(placed, scene);
  if (w) info("a3syn: warning: " + *w);
  return w;
}

}  // namespace a3syn::cli
