#pragma once
// The output directory, all or nothing (issue 10 item 3). A run works in "<out>.partial"
// beside <out>: stage results (stages/*.json), views and the backends' cache land there as
// they finish, so an interrupted run leaves <out> untouched and a rerun with the same inputs
// resumes from its last finished stage. commit() swaps the work folder and <out> in one
// rename, so an earlier a3syn output there stays whole until the new one has replaced it.
// A work folder with no finished stage is worth nothing: a failure removes it
// (discard_if_empty) and so does SIGINT/SIGTERM (core/temp_cleanup.h); one with finished
// stages is the resume point and stays (its temporary files do not).
#include <filesystem>
#include <string>

#include "a3syn/core/serial_worker.h"
#include "a3syn/pipeline/pipeline.h"

namespace a3syn {

class RunDirectory : public StageStore {
 public:
  //! \param key identifies the inputs; saved stages of another key are discarded.
  //! InvalidInput when out exists and is not an a3syn output (a file, or a folder without
  //! result.json); IoError when the work folder cannot be created.
  RunDirectory(const std::filesystem::path& out, const std::string& key);
  ~RunDirectory() override;
  RunDirectory(const RunDirectory&) = delete;
  RunDirectory& operator=(const RunDirectory&) = delete;

  const std::filesystem::path& out() const { return out_; }
  const std::filesystem::path& work() const { return work_; }
  //! Where backends keep their record/replay cache unless --cache names another.
  std::filesystem::path cache_dir() const { return work_ / "cache"; }
  //! Stages found from an earlier, interrupted run with the same key.
  int resumable() const { return resumable_; }

  std::optional<nlohmann::json> load(const std::string& name) override;
  //! Waits for the views written so far first, so that a saved stage always has its views.
  void save(const std::string& name, const nlohmann::json& record) override;
  //! Encodes and writes in the background (the image is copied); an error surfaces at the
  //! next save() or commit().
  void write_image(const std::string& relative, const Image& image) override;

  //! Removes the work folder when no stage has finished in it (a run that failed early
  //! leaves nothing behind; one with finished stages keeps them for the resume).
  void discard_if_empty();

  //! Puts the work folder in out's place after the views are written (an earlier output
  //! there is removed after). IoError when that fails; out is then as it was.
  void commit();

 private:
  //! The work folder is no longer removed by a signal (a stage finished, or it is gone).
  void keep_on_signal();

  std::filesystem::path out_, work_;
  std::string key_;
  int resumable_ = 0;
  int signal_slot_ = -1;  //!< core/temp_cleanup.h slot while a signal removes the work folder
  SerialWorker images_;   //!< last: destroyed (and drained) before the paths it writes to
};

//! True when out has an interrupted run ("<out>.partial") started with this key.
bool has_resumable_run(const std::filesystem::path& out, const std::string& key);

//! A short stable hash (FNV-1a 64, hex) of text, for run keys.
std::string stable_hash(const std::string& text);

//! Hash of a file's bytes (IoError when it cannot be read).
std::string file_hash(const std::filesystem::path& path);

}  // namespace a3syn
