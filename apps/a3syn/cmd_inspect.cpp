// a3syn inspect ASSET [--json]: what is in a file, at a glance.
#include <algorithm>
#include <iostream>
#include <nlohmann/json.hpp>
#include <vector>

#include "a3syn/asset/load.h"
#include "a3syn/core/bounding_box.h"
#include "a3syn/core/format.h"
#include "a3syn/pipeline/placement.h"
#include "a3syn/rig/posed_mesh.h"
#include "cli_util.h"
#include "load_object.h"

namespace a3syn::cli {

namespace {

// Depth of every node below the roots, breadth first: no recursion, so a file's node chain
// cannot overflow the stack, and linear in the node count.
std::vector<int> node_depths(const RiggedAsset& a) {
  std::vector<int> depth(a.nodes.size(), 0);
  std::vector<int> queue(a.roots.begin(), a.roots.end());
  for (int r : a.roots) depth[r] = 1;
  for (std::size_t k = 0; k < queue.size(); ++k)
    for (int c : a.nodes[queue[k]].children)
      if (depth[c] == 0) {
        depth[c] = depth[queue[k]] + 1;
        queue.push_back(c);
      }
  return depth;
}

// Vertices, triangles and morph targets per mesh; the totals are added to total_v, total_f.
nlohmann::json describe_meshes(const RiggedAsset& a, std::size_t& total_v, std::size_t& total_f) {
  nlohmann::json meshes = nlohmann::json::array();
  for (std::size_t m = 0; m < a.meshes.size(); ++m) {
    std::size_t v = 0, f = 0;
    for (const Primitive& p : a.meshes[m].primitives) {
      v += p.positions.size();
      f += p.triangles.size();
    }
    total_v += v;
    total_f += f;
    meshes.push_back({{"index", m},
                      {"name", a.meshes[m].name},
                      {"primitives", a.meshes[m].primitives.size()},
                      {"vertices", v},
                      {"triangles", f},
                      {"morph_targets", morph_target_count(a.meshes[m])}});
  }
  return meshes;
}

// Depth of a skin's joint tree: the most joints on one chain of parents. Joints are visited
// parents first (by node depth), so each joint's count is its joint parent's plus one.
int joint_tree_depth(const RiggedAsset& a, const Skin& skin, const std::vector<int>& node_depth) {
  std::vector<char> is_joint(a.nodes.size(), 0);
  for (int j : skin.joints) is_joint[j] = 1;
  std::vector<int> joints(skin.joints.begin(), skin.joints.end());
  std::sort(joints.begin(), joints.end(),
            [&](int x, int y) { return node_depth[x] < node_depth[y]; });
  std::vector<int> chain(a.nodes.size(), 0);
  int depth = 0;
  for (int j : joints) {
    int p = a.nodes[j].parent;
    while (p >= 0 && !is_joint[p]) p = a.nodes[p].parent;
    chain[j] = (p >= 0 ? chain[p] : 0) + 1;
    depth = std::max(depth, chain[j]);
  }
  return depth;
}

// Size of the rest pose in world space (what a scene sees), and the unit it suggests; null
// for a rig that cannot be posed.
nlohmann::json describe_size(const RiggedAsset& a) {
  BoundingBox box;
  try {
    box = bounding_box(posed_mesh(a, rest_state(a)).vertices);
  } catch (const std::exception&) {
    // A rig that cannot be posed is `check`'s finding; inspect still lists the file.
  }
  if (box.empty()) return nullptr;
  const Vec3 e = box.size();
  return {{"min", {box.lo.x(), box.lo.y(), box.lo.z()}},
          {"max", {box.hi.x(), box.hi.y(), box.hi.z()}},
          {"extent", {e.x(), e.y(), e.z()}},
          {"height", e.y()},
          {"longest_side", e.maxCoeff()},
          {"diagonal", box.diagonal()},
          {"likely_unit", likely_unit(e.maxCoeff())}};
}

nlohmann::json describe(const RiggedAsset& a) {
  const std::vector<int> node_depth = node_depths(a);
  std::size_t total_v = 0, total_f = 0;
  const nlohmann::json meshes = describe_meshes(a, total_v, total_f);
  nlohmann::json skins = nlohmann::json::array();
  for (std::size_t s = 0; s < a.skins.size(); ++s)
    skins.push_back({{"index", s},
                     {"name", a.skins[s].name},
                     {"joints", a.skins[s].joints.size()},
                     {"depth", joint_tree_depth(a, a.skins[s], node_depth)}});
  nlohmann::json clips = nlohmann::json::array();
  for (const Clip& c : a.clips)
    clips.push_back({{"name", c.name}, {"duration", c.duration}, {"channels", c.channels.size()}});
  nlohmann::json textures = nlohmann::json::array();
  for (const Texture& t : a.textures)
    textures.push_back(
        {{"name", t.name}, {"width", t.width}, {"height", t.height}, {"mime_type", t.mime_type}});
  const int depth =
      node_depth.empty() ? 0 : *std::max_element(node_depth.begin(), node_depth.end());
  return {{"file", a.source.string()},
          {"nodes", a.nodes.size()},
          {"node_tree_depth", depth},
          {"meshes", meshes},
          {"vertices", total_v},
          {"triangles", total_f},
          {"skins", skins},
          {"materials", a.materials.size()},
          {"textures", textures},
          {"clips", clips},
          {"bounding_box", describe_size(a)},
          {"copyright", a.copyright},
          {"generator", a.generator},
          {"warnings", a.warnings}};
}

}  // namespace

void register_inspect(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("inspect", "list meshes, skins, joints, clips and textures of an asset");
  static std::filesystem::path path;
  static bool json = false;
  cmd->add_option("ASSET", path, "glTF/GLB, FBX or COLLADA file")->required();
  cmd->add_flag("--json", json, "print JSON instead of text");
  cmd->callback([] {
    const RiggedAsset a = load_asset_logged(path);
    const nlohmann::json d = describe(a);
    if (json) {
      std::cout << d.dump(1) << "\n";
      return;
    }
    std::cout << path.string() << "\n";
    std::cout << "  nodes      " << d["nodes"] << " (tree depth " << d["node_tree_depth"] << ")\n";
    std::cout << "  meshes     " << a.meshes.size() << ": " << d["vertices"] << " vertices, "
              << d["triangles"] << " triangles\n";
    for (const auto& m : d["meshes"])
      std::cout << "    [" << m["index"] << "] " << m["name"].get<std::string>() << ": "
                << m["vertices"] << " vertices, " << m["triangles"] << " triangles, "
                << m["primitives"] << " primitives"
                << (m["morph_targets"].get<int>()
                        ? ", " + m["morph_targets"].dump() + " morph targets"
                        : "")
                << "\n";
    std::cout << "  skins      " << a.skins.size() << "\n";
    for (const auto& s : d["skins"])
      std::cout << "    [" << s["index"] << "] " << s["name"].get<std::string>() << ": "
                << s["joints"] << " joints, depth " << s["depth"] << "\n";
    std::cout << "  clips      " << a.clips.size() << "\n";
    for (const auto& c : d["clips"]) {
      std::cout << "    " << c["name"].get<std::string>() << "  "
                << format("%.3f s", c["duration"].get<double>()) << "\n";
    }
    std::cout << "  materials  " << a.materials.size() << "\n";
    std::cout << "  textures   " << a.textures.size() << "\n";
    for (const auto& t : d["textures"])
      std::cout << "    " << t["name"].get<std::string>() << " " << t["width"] << "x" << t["height"]
                << " " << t["mime_type"].get<std::string>() << "\n";
    if (const nlohmann::json& b = d["bounding_box"]; b.is_object()) {
      const auto v3 = [](const nlohmann::json& v) {
        return format("%.4g, %.4g, %.4g", v[0].get<double>(), v[1].get<double>(),
                      v[2].get<double>());
      };
      const std::string unit = b["likely_unit"];
      std::cout << "  bbox       (" << v3(b["min"]) << ") to (" << v3(b["max"]) << "), extent ("
                << v3(b["extent"]) << ")\n"
                << format("  height     %.4g (longest side %.4g, likely in %s%s)\n",
                          b["height"].get<double>(), b["longest_side"].get<double>(), unit.c_str(),
                          unit == "m" ? "" : "; a3syn pose --size METRES sets the size");
    }
    if (!a.copyright.empty()) std::cout << "  copyright  " << a.copyright << "\n";
    std::cout << "  warnings   " << a.warnings.size() << "\n";
    for (const auto& w : a.warnings) std::cout << "    " << w << "\n";
  });
}

}  // namespace a3syn::cli
