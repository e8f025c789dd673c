#include "a3syn/core/file_io.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <system_error>

#include "a3syn/core/errors.h"
#include "a3syn/core/json_text.h"
#include "a3syn/core/output_batch.h"
#include "a3syn/core/temp_cleanup.h"

namespace a3syn {

namespace fs = std::filesystem;

void require_regular_file(const fs::path& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) throw IoError(path.string() + ": file not found");
  if (fs::is_directory(st)) throw InvalidInput(path.string() + ": is a directory, not a file");
  // A FIFO or a device would block or never end: inputs must be regular files.
  if (!fs::is_regular_file(st))
    throw InvalidInput(path.string() + ": not a regular file (a pipe, socket or device)");
}

std::string read_file_head(const fs::path& path, std::size_t n) {
  require_regular_file(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path.string() + ": cannot open for reading");
  std::string head(n, '\0');
  in.read(head.data(), static_cast<std::streamsize>(n));
  head.resize(static_cast<std::size_t>(std::max<std::streamsize>(in.gcount(), 0)));
  return head;
}

std::vector<std::uint8_t> read_file_bytes(const fs::path& path) {
  require_regular_file(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path.string() + ": cannot open for reading");
  // Read in chunks rather than trusting the reported size (proc files report 0).
  std::vector<std::uint8_t> bytes;
  char chunk[1 << 16];
  while (in.read(chunk, sizeof(chunk)) || in.gcount() > 0)
    bytes.insert(bytes.end(), chunk, chunk + in.gcount());
  if (in.bad()) throw IoError(path.string() + ": read failed");
  return bytes;
}

std::string read_file_text(const fs::path& path) {
  const std::vector<std::uint8_t> bytes = read_file_bytes(path);
  return std::string(bytes.begin(), bytes.end());
}

nlohmann::json read_json_file(const fs::path& path) {
  return parse_json_text(read_file_text(path), path.string());
}

nlohmann::json parse_json_text(const std::string& text, const std::string& name) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    // Parse errors and numbers beyond double range (out_of_range 406) alike: bad input.
    throw InvalidInput(name + ": invalid JSON: " + e.what());
  }
}

namespace {

thread_local OutputBatch* t_active_batch = nullptr;

void remove_quietly(const fs::path& p) {
  std::error_code ec;
  fs::remove(p, ec);
}

//! Moves tmp over path; on failure removes tmp and throws IoError naming path.
void move_into_place(const fs::path& tmp, const fs::path& path) {
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    remove_quietly(tmp);
    throw IoError(path.string() + ": cannot move output into place: " + ec.message());
  }
}

}  // namespace

void write_file_atomic(const fs::path& path, const void* data, std::size_t size) {
  std::error_code ec;
  const fs::path parent = path.has_parent_path() ? path.parent_path() : fs::path(".");
  fs::create_directories(parent, ec);
  if (ec) throw IoError(parent.string() + ": cannot create directory: " + ec.message());
  std::random_device rd;
  const fs::path tmp = parent / ("." + path.filename().string() + ".tmp" + std::to_string(rd()));
  // Registered before it exists, so a signal at any moment finds it (unlinking a path not yet
  // created is harmless).
  const int slot = register_temp_file(tmp);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      unregister_temp_file(slot);
      throw IoError(path.string() + ": cannot open for writing");
    }
    out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
    out.flush();
    if (!out) {
      out.close();
      remove_quietly(tmp);
      unregister_temp_file(slot);
      throw IoError(path.string() + ": write failed (disk full?)");
    }
  }
  if (OutputBatch* batch = OutputBatch::active()) {
    batch->stage(tmp, slot, path);
    return;
  }
  try {
    move_into_place(tmp, path);
  } catch (...) {
    unregister_temp_file(slot);
    throw;
  }
  unregister_temp_file(slot);
}

void check_output_path(const fs::path& path, const std::string& flag, OutputKind kind) {
  const std::string where = flag + " " + path.string();
  if (path.empty()) throw InvalidInput(flag + ": the output path is empty");
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (fs::exists(st)) {
    if (kind == OutputKind::file && fs::is_directory(st))
      throw InvalidInput(where + ": is a directory; give a file name");
    if (kind == OutputKind::directory && !fs::is_directory(st))
      throw InvalidInput(where + ": exists and is not a directory");
    // Renaming over a device or a FIFO would replace it (as root, even /dev/null).
    if (kind == OutputKind::file && !fs::is_regular_file(st))
      throw InvalidInput(where + ": exists and is not a regular file (a pipe, socket or device)");
  }
  // The nearest folder that exists: the output's own folders are created below it.
  fs::path parent = fs::absolute(path, ec).parent_path();
  while (!parent.empty() && !fs::exists(parent, ec) && parent != parent.root_path())
    parent = parent.parent_path();
  if (!fs::is_directory(parent, ec))
    throw InvalidInput(where + ": " + parent.string() + " is not a directory");
  if (::access(parent.c_str(), W_OK | X_OK) != 0)
    throw InvalidInput(where + ": cannot write in " + parent.string() + " (" +
                       std::error_code(errno, std::generic_category()).message() + ")");
}

OutputBatch::OutputBatch() : previous_(t_active_batch) { t_active_batch = this; }

OutputBatch::~OutputBatch() {
  for (const Staged& s : staged_) {
    remove_quietly(s.tmp);
    unregister_temp_file(s.slot);
  }
  t_active_batch = previous_;
}

OutputBatch* OutputBatch::active() { return t_active_batch; }

void OutputBatch::stage(const fs::path& tmp, int slot, const fs::path& path) {
  staged_.push_back({tmp, path, slot});
}

void OutputBatch::commit() {
  // No more staging once committing: later writes on this thread go straight to their files.
  t_active_batch = previous_;
  for (const Staged& s : staged_) {
    std::error_code ec;
    if (fs::is_directory(s.path, ec))
      throw IoError(s.path.string() + ": is a directory, cannot write the output there");
  }
  while (!staged_.empty()) {
    const Staged s = staged_.front();
    staged_.erase(staged_.begin());
    try {
      move_into_place(s.tmp, s.path);
    } catch (...) {
      unregister_temp_file(s.slot);
      throw;
    }
    unregister_temp_file(s.slot);
  }
}

void write_file_atomic(const fs::path& path, const std::string& text) {
  write_file_atomic(path, text.data(), text.size());
}

void write_json_file(const fs::path& path, const nlohmann::json& j, int indent) {
  write_file_atomic(path, j.dump(indent) + "\n");
}

}  // namespace a3syn
