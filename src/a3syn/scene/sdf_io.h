#pragma once
// SDF grid files, so repeated jobs reuse a grid: the 8 bytes "A3SYNSDF", a little-endian
// uint64 header length, a JSON header {"format": "a3syn-sdf/1", "dims": [nx, ny, nz],
// "origin": [x, y, z], "voxel": h, "dtype": "float32", "order": "x fastest, then y, then z",
// "source": ...}, then nx*ny*nz little-endian float32 values.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "a3syn/scene/scene_sdf.h"

namespace a3syn {

//! Writes atomically (a failed write leaves nothing). source is recorded in the header.
void save_scene_sdf(const std::filesystem::path& path, const SceneSdf& sdf,
                    const std::string& source = "");

//! Whether path starts with the grid signature (a grid, not a mesh); the errors of
//! require_regular_file (core/file_io.h) when it is missing or not a regular file.
bool is_scene_sdf_file(const std::filesystem::path& path);

//! Reads a grid; IoError/InvalidInput naming the file for a missing, foreign, truncated or
//! inconsistent file.
SceneSdf load_scene_sdf(const std::filesystem::path& path);

//! The same from the bytes of a grid file; name is used in messages.
SceneSdf parse_scene_sdf(const std::vector<std::uint8_t>& bytes, const std::string& name);

}  // namespace a3syn
