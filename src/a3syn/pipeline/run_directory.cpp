#include "a3syn/pipeline/run_directory.h"

#include <fcntl.h>
#include <stdio.h>

#include <cerrno>
#include <cstdio>
#include <system_error>

#include "a3syn/core/errors.h"
#include "a3syn/core/file_io.h"
#include "a3syn/core/format.h"
#include "a3syn/core/json_values.h"
#include "a3syn/core/png_io.h"
#include "a3syn/core/temp_cleanup.h"

namespace a3syn {
namespace fs = std::filesystem;

namespace {

std::uint64_t fnv(const void* data, std::size_t n, std::uint64_t h = 1469598103934665603ull) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

std::string hex(std::uint64_t h) { return format("%016llx", static_cast<unsigned long long>(h)); }

bool is_a3syn_output(const fs::path& dir) {
  return fs::exists(dir / "result.json") || fs::exists(dir / "a3syn-run.json");
}

fs::path work_folder(const fs::path& out) {
  fs::path clean = out;
  if (clean.filename().empty()) clean = clean.parent_path();
  return clean.string() + ".partial";
}

bool same_key(const fs::path& work, const std::string& key) {
  try {
    const fs::path marker = work / "a3syn-run.json";
    return fs::exists(marker) && json_string_is(read_json_file(marker), "key", key);
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace

bool has_resumable_run(const fs::path& out, const std::string& key) {
  return !out.empty() && same_key(work_folder(out), key);
}

std::string stable_hash(const std::string& text) { return hex(fnv(text.data(), text.size())); }

std::string file_hash(const fs::path& path) {
  const std::vector<std::uint8_t> b = read_file_bytes(path);
  return hex(fnv(b.data(), b.size()));
}

RunDirectory::RunDirectory(const fs::path& out, const std::string& key) : out_(out), key_(key) {
  if (out_.empty()) throw InvalidInput("-o: the output directory must not be empty");
  std::error_code ec;
  if (fs::exists(out_, ec)) {
    if (!fs::is_directory(out_))
      throw InvalidInput("-o " + out_.string() + ": exists and is not a directory");
    if (!fs::is_empty(out_, ec) && !is_a3syn_output(out_))
      throw InvalidInput("-o " + out_.string() +
                         ": exists and is not an a3syn output directory (no result.json); "
                         "choose another path");
  }
  work_ = work_folder(out_);
  if (fs::exists(work_, ec) && !same_key(work_, key_)) fs::remove_all(work_, ec);
  if (fs::is_directory(work_ / "stages", ec))
    for (const auto& e : fs::directory_iterator(work_ / "stages", ec))
      if (e.path().extension() == ".json") ++resumable_;
  // A work folder without a finished stage is registered for removal before it is made: a
  // SIGTERM between making it and registering it left it behind (seen under ASan, where the
  // window is wider: CliHardening.KilledRunLeavesTheEarlierOutputAndNoTemporaries).
  if (resumable_ == 0) signal_slot_ = register_temp_dir(work_);
  try {
    fs::create_directories(work_ / "stages", ec);
    if (ec || !fs::is_directory(work_ / "stages"))
      throw IoError("-o " + out_.string() + ": cannot create the work folder " + work_.string() +
                    (ec ? " (" + ec.message() + ")" : std::string()));
    write_json_file(work_ / "a3syn-run.json", {{"format", "a3syn-run/1"}, {"key", key_}});
  } catch (...) {
    // No destructor runs for a constructor that throws: release the slot here, and the
    // folder when it holds nothing worth resuming.
    if (resumable_ == 0) fs::remove_all(work_, ec);
    keep_on_signal();
    throw;
  }
}

RunDirectory::~RunDirectory() { keep_on_signal(); }

void RunDirectory::keep_on_signal() {
  unregister_temp_file(signal_slot_);
  signal_slot_ = -1;
}

std::optional<nlohmann::json> RunDirectory::load(const std::string& name) {
  const fs::path p = work_ / "stages" / (name + ".json");
  if (!fs::exists(p)) return std::nullopt;
  try {
    nlohmann::json j = read_json_file(p);
    if (!json_string_is(j, "key", key_) || !j.contains("record")) return std::nullopt;
    return j["record"];
  } catch (const InvalidInput&) {
    return std::nullopt;  // a damaged record is redone, not trusted
  }
}

void RunDirectory::save(const std::string& name, const nlohmann::json& record) {
  images_.wait();
  write_json_file(work_ / "stages" / (name + ".json"), {{"key", key_}, {"record", record}});
  keep_on_signal();  // now a resume point
}

void RunDirectory::write_image(const std::string& relative, const Image& image) {
  // Views are intermediate pictures a run writes by the dozen: speed over file size, and
  // encoded on the second core while the run goes on (about a sixth of a case's CPU time).
  images_.post([path = work_ / relative, image] { write_png(path, image, PngCompression::Fast); });
}

void RunDirectory::discard_if_empty() {
  images_.drain();  // a failing run: the error that brought it here is the one to report
  std::error_code ec;
  bool any = false;
  for (const auto& e : fs::directory_iterator(work_ / "stages", ec))
    any = any || e.path().extension() == ".json";
  if (!any) fs::remove_all(work_, ec);
  keep_on_signal();
}

void RunDirectory::commit() {
  images_.wait();
  std::error_code ec;
  // A signal from here on must not take the finished folder: it is about to be the output.
  keep_on_signal();
  if (!fs::exists(out_, ec)) {
    fs::rename(work_, out_, ec);
    if (ec)
      throw IoError("cannot rename " + work_.string() + " to " + out_.string() + ": " +
                    ec.message());
    return;
  }
  // One exchange, not "move the old aside, move the new in": killed between those two, a run
  // would leave no output at all. The earlier output comes back under the work folder's name
  // and is removed under another, so no later run mistakes it for an interrupted one.
  const fs::path old = work_.string() + ".old";
  if (::renameat2(AT_FDCWD, work_.c_str(), AT_FDCWD, out_.c_str(), RENAME_EXCHANGE) != 0) {
    const int err = errno;
    // A file system without the exchange (EINVAL): two renames, the old output put back
    // when the second fails.
    if (err != EINVAL && err != ENOSYS)
      throw IoError("cannot put " + work_.string() + " in the place of " + out_.string() + ": " +
                    std::error_code(err, std::generic_category()).message());
    fs::remove_all(old, ec);
    fs::rename(out_, old, ec);
    if (ec)
      throw IoError("cannot move the earlier output " + out_.string() + " aside: " + ec.message());
    fs::rename(work_, out_, ec);
    if (ec) {
      const std::string why = ec.message();
      fs::rename(old, out_, ec);
      throw IoError("cannot rename " + work_.string() + " to " + out_.string() + ": " + why);
    }
    fs::remove_all(old, ec);
    return;
  }
  fs::remove_all(old, ec);
  fs::rename(work_, old, ec);
  fs::remove_all(ec ? work_ : old, ec);
}

}  // namespace a3syn
