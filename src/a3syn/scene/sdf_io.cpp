#include "a3syn/scene/sdf_io.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

#include "a3syn/core/errors.h"
#include "a3syn/core/file_io.h"

namespace a3syn {

namespace {

constexpr char kMagic[8] = {'A', '3', 'S', 'Y', 'N', 'S', 'D', 'F'};
static_assert(std::endian::native == std::endian::little, "sdf files are little-endian");

}  // namespace

void save_scene_sdf(const std::filesystem::path& path, const SceneSdf& sdf,
                    const std::string& source) {
  const SdfGrid& g = sdf.grid();
  nlohmann::json header = {{"format", "a3syn-sdf/1"},
                           {"dims", {g.dims[0], g.dims[1], g.dims[2]}},
                           {"origin", {g.origin[0], g.origin[1], g.origin[2]}},
                           {"voxel", g.voxel},
                           {"dtype", "float32"},
                           {"order", "x fastest, then y, then z"},
                           {"sign",
                            "negative inside: winding number above clamp(winding number at the "
                            "nearest triangle's centroid, 0, 1/2)"},
                           {"source", source}};
  const std::string text = header.dump();
  const std::uint64_t length = text.size();
  const std::size_t data_bytes = sdf.values().size() * sizeof(float);
  std::string bytes;
  bytes.reserve(sizeof(kMagic) + sizeof(length) + text.size() + data_bytes);
  bytes.append(kMagic, sizeof(kMagic));
  bytes.append(reinterpret_cast<const char*>(&length), sizeof(length));
  bytes += text;
  bytes.append(reinterpret_cast<const char*>(sdf.values().data()), data_bytes);
  write_file_atomic(path, bytes.data(), bytes.size());
}

bool is_scene_sdf_file(const std::filesystem::path& path) {
  return read_file_head(path, sizeof(kMagic)) == std::string(kMagic, sizeof(kMagic));
}

SceneSdf load_scene_sdf(const std::filesystem::path& path) {
  return parse_scene_sdf(read_file_bytes(path), path.string());
}

SceneSdf parse_scene_sdf(const std::vector<std::uint8_t>& bytes, const std::string& name) {
  std::uint64_t length = 0;
  if (bytes.size() < sizeof(kMagic) + sizeof(length) ||
      std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0)
    throw InvalidInput(name + ": not an a3syn SDF grid (missing the A3SYNSDF signature)");
  std::memcpy(&length, bytes.data() + sizeof(kMagic), sizeof(length));
  const std::size_t head = sizeof(kMagic) + sizeof(length);
  if (length > bytes.size() - head)
    throw InvalidInput(name + ": truncated SDF grid (header of " + std::to_string(length) +
                       " bytes, file of " + std::to_string(bytes.size()) + ")");
  nlohmann::json header;
  try {
    header = nlohmann::json::parse(bytes.begin() + static_cast<std::ptrdiff_t>(head),
                                   bytes.begin() + static_cast<std::ptrdiff_t>(head + length));
  } catch (const nlohmann::json::exception& e) {
    throw InvalidInput(name + ": SDF grid header is not JSON: " + e.what());
  }
  SdfGrid g;
  try {
    if (header.at("format").get<std::string>() != "a3syn-sdf/1")
      throw InvalidInput(name + ": unsupported SDF format " + header.at("format").dump());
    if (header.at("dtype").get<std::string>() != "float32")
      throw InvalidInput(name + ": unsupported SDF dtype " + header.at("dtype").dump());
    for (int a = 0; a < 3; ++a) {
      // get<int> would truncate 2.5 to 2 and wrap 1e12; a side beyond 65536 points is no
      // grid this program writes, and the product stays far inside 64 bits.
      const nlohmann::json& d = header.at("dims").at(static_cast<std::size_t>(a));
      const double side = d.is_number() ? d.get<double>() : -1.0;
      if (!(side >= 1 && side <= 65536) || side != std::floor(side))
        throw InvalidInput(name + ": SDF grid header dims[" + std::to_string(a) +
                           "] = " + d.dump() + " is not a whole number from 1 to 65536");
      g.dims[a] = static_cast<int>(side);
      g.origin[a] = header.at("origin").at(static_cast<std::size_t>(a)).get<double>();
    }
    g.voxel = header.at("voxel").get<double>();
  } catch (const nlohmann::json::exception& e) {
    throw InvalidInput(name + ": SDF grid header is incomplete: " + e.what());
  }
  if (g.dims.minCoeff() < 1 || !(g.voxel > 0) || !std::isfinite(g.voxel) || !g.origin.allFinite())
    throw InvalidInput(name + ": SDF grid header has bad dims, origin or voxel");
  const std::size_t count = g.point_count();
  constexpr std::size_t kMaxPoints = std::size_t{1} << 32;
  if (count > kMaxPoints)
    throw InvalidInput(name + ": SDF grid header claims " + std::to_string(count) +
                       " points, more than the limit of 2^32");
  const std::size_t data = bytes.size() - head - length;
  if (data != count * sizeof(float))
    throw InvalidInput(name + ": SDF grid holds " + std::to_string(data) + " data bytes, " +
                       std::to_string(count * sizeof(float)) + " expected for " +
                       std::to_string(g.dims[0]) + "x" + std::to_string(g.dims[1]) + "x" +
                       std::to_string(g.dims[2]));
  std::vector<float> values(count);
  if (count > 0) std::memcpy(values.data(), bytes.data() + head + length, data);
  return SceneSdf(g, std::move(values));
}

}  // namespace a3syn
