#pragma once
// The outputs of one command, all or none: check_output_path on each before any work, then
// an OutputBatch around the writing. While a batch is alive, write_file_atomic on this
// thread only writes its temporary file; commit() then moves every one into place. A batch
// destroyed without commit (an exception: a later output could not be written) removes its
// temporaries, so `render -o ok.png --mask BAD/x.png` leaves no ok.png.
#include <filesystem>
#include <string>
#include <vector>

namespace a3syn {

enum class OutputKind { file, directory };

//! Checks that path can receive an output before anything is computed, so a bad last output
//! does not cost the whole run: not a directory where a file is wanted (nor a file or a
//! device where a directory or a file is), no file in the way of its parent folders, and write
//! permission in the nearest existing one. InvalidInput "<flag> <path>: ..." otherwise.
void check_output_path(const std::filesystem::path& path, const std::string& flag,
                       OutputKind kind = OutputKind::file);

class OutputBatch {
 public:
  OutputBatch();
  ~OutputBatch();
  OutputBatch(const OutputBatch&) = delete;
  OutputBatch& operator=(const OutputBatch&) = delete;

  //! Renames the temporaries over their destinations, in the order they were written. Checks
  //! first that no destination is a directory, the one rename failure a path can predict; a
  //! rename that still fails leaves the earlier outputs in place and removes the rest.
  void commit();

  //! Used by write_file_atomic: the temporary tmp (registered in slot) becomes path on commit.
  void stage(const std::filesystem::path& tmp, int slot, const std::filesystem::path& path);
  //! This thread's innermost uncommitted batch, or null.
  static OutputBatch* active();

 private:
  struct Staged {
    std::filesystem::path tmp, path;
    int slot;
  };
  std::vector<Staged> staged_;
  OutputBatch* previous_;
};

}  // namespace a3syn
