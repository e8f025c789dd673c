// `a3syn convert` of every shared rig keeps what the file says (issue 11 item 2): every
// material factor, every `extras`, asset.copyright and generator, names (scenes too), and the
// shared animation inputs, so no file grows by more than 5%. Compared field by field against
// the input's own JSON.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "support/run_cli.h"
#include "support/shared_data.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json glb_json(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::vector<char> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_GE(b.size(), 20u) << p;
  if (b.size() < 20) return json::object();
  std::uint32_t n = 0;
  std::memcpy(&n, b.data() + 12, 4);
  return json::parse(b.begin() + 20, b.begin() + 20 + n);
}

json member(const json& j, const char* key) { return j.contains(key) ? j[key] : json(); }

//! The glTF defaults made explicit, so an omitted field and its default compare equal.
json material_fields(const json& m) {
  const json pbr = member(m, "pbrMetallicRoughness");
  return {{"name", member(m, "name")},
          {"baseColorFactor", pbr.value("baseColorFactor", json::array({1, 1, 1, 1}))},
          {"metallicFactor", pbr.value("metallicFactor", 1.0)},
          {"roughnessFactor", pbr.value("roughnessFactor", 1.0)},
          {"baseColorTexture", pbr.contains("baseColorTexture")},
          {"emissiveFactor", m.value("emissiveFactor", json::array({0, 0, 0}))},
          {"alphaMode", m.value("alphaMode", "OPAQUE")},
          {"doubleSided", m.value("doubleSided", false)},
          {"extras", member(m, "extras")}};
}

void expect_near_json(const json& a, const json& b, const std::string& where) {
  if (a.is_number() && b.is_number()) {
    EXPECT_NEAR(a.get<double>(), b.get<double>(), 1e-6) << where;
  } else if (a.is_array() && b.is_array() && a.size() == b.size()) {
    for (std::size_t i = 0; i < a.size(); ++i) expect_near_json(a[i], b[i], where);
  } else {
    EXPECT_EQ(a, b) << where;
  }
}

TEST(ConvertLossless, EverySharedRigKeepsFactorsExtrasCreditAndSize) {
  A3SYN_REQUIRE_SHARED();
  const fs::path dir = fs::temp_directory_path() / ("a3syn_convert_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  int rigs = 0;
  for (const auto& e : fs::directory_iterator(a3syn::test::shared_dir() / "assets" / "rigs")) {
    if (e.path().extension() != ".glb") continue;
    ++rigs;
    const std::string name = e.path().stem().string();
    const fs::path out = dir / (name + ".glb");
    const auto r =
        a3syn::test::run_cli("-q convert '" + e.path().string() + "' -o '" + out.string() + "'");
    ASSERT_EQ(r.exit_code, 0) << name << ": " << r.err;
    const json in = glb_json(e.path()), got = glb_json(out);
    // Credit and provenance.
    EXPECT_EQ(member(got["asset"], "copyright"), member(in["asset"], "copyright")) << name;
    if (in["asset"].contains("generator")) {
      EXPECT_NE(
          got["asset"].value("generator", "").find(in["asset"]["generator"].get<std::string>()),
          std::string::npos)
          << name << ": generator " << got["asset"];
    }
    EXPECT_EQ(member(got["asset"], "extras"), member(in["asset"], "extras")) << name;
    // Scene name and extras of the default scene.
    const json& s_in = in["scenes"][in.value("scene", 0)];
    EXPECT_EQ(member(got["scenes"][0], "name"), member(s_in, "name")) << name;
    EXPECT_EQ(member(got["scenes"][0], "extras"), member(s_in, "extras")) << name;
    // Materials field by field, in order.
    ASSERT_EQ(got["materials"].size(), in["materials"].size()) << name;
    for (std::size_t m = 0; m < in["materials"].size(); ++m)
      expect_near_json(material_fields(got["materials"][m]), material_fields(in["materials"][m]),
                       name + " material " + std::to_string(m));
    // Nodes keep their order: names and extras per index.
    ASSERT_GE(got["nodes"].size(), in["nodes"].size()) << name;
    for (std::size_t n = 0; n < in["nodes"].size(); ++n) {
      EXPECT_EQ(member(got["nodes"][n], "name"), member(in["nodes"][n], "name")) << name << n;
      EXPECT_EQ(member(got["nodes"][n], "extras"), member(in["nodes"][n], "extras")) << name << n;
    }
    // Meshes, skins, animations: the (name, extras) pairs of the input are all there.
    for (const char* kind : {"meshes", "skins", "animations"}) {
      std::multiset<std::string> want, have;
      for (const json& x : member(in, kind))
        want.insert(member(x, "name").dump() + member(x, "extras").dump());
      for (const json& x : member(got, kind))
        have.insert(member(x, "name").dump() + member(x, "extras").dump());
      for (const std::string& w : want)
        EXPECT_TRUE(have.count(w)) << name << " " << kind << " lost " << w;
    }
    const auto before = fs::file_size(e.path()), after = fs::file_size(out);
    std::printf("%-16s %9ju -> %9ju bytes (%+.1f%%)\n", name.c_str(), std::uintmax_t(before),
                std::uintmax_t(after), 100.0 * (double(after) / double(before) - 1.0));
    EXPECT_LE(double(after), 1.05 * double(before)) << name << " grew by more than 5%";
  }
  EXPECT_GT(rigs, 0);
  fs::remove_all(dir);
}

}  // namespace
