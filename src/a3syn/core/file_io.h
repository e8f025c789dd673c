#pragma once
// File reading and all-or-nothing writing: an output file either appears complete or not at all.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace a3syn {

//! Throws unless path is a regular file: IoError when it is missing, InvalidInput for a
//! directory, a FIFO, a socket or a device (reading one would block or never end).
void require_regular_file(const std::filesystem::path& path);

//! Up to n bytes from the start of a regular file (fewer when it is shorter), for telling
//! formats apart by their signature; the same errors as require_regular_file.
std::string read_file_head(const std::filesystem::path& path, std::size_t n);

//! Whole file as bytes; IoError naming the path when it cannot be read.
std::vector<std::uint8_t> read_file_bytes(const std::filesystem::path& path);

//! Whole file as text; IoError naming the path when it cannot be read.
std::string read_file_text(const std::filesystem::path& path);

//! Parses a JSON file; InvalidInput "<path>: invalid JSON: ..." when it is not JSON.
nlohmann::json read_json_file(const std::filesystem::path& path);

//! Writes bytes to a temporary file beside path, then renames it over path, so a failure
//! never leaves a half-written file. Creates missing parent directories.
void write_file_atomic(const std::filesystem::path& path, const void* data, std::size_t size);
void write_file_atomic(const std::filesystem::path& path, const std::string& text);

//! JSON with indent (-1 = compact) written atomically.
void write_json_file(const std::filesystem::path& path, const nlohmann::json& j, int indent = 1);

}  // namespace a3syn
