#pragma once
// Temporary files and folders that a signal must not leave behind: write_file_atomic registers
// each temporary file while it exists, a run's work folder registers itself while it holds
// nothing worth resuming (pipeline/run_directory.h), and the handler installed by
// remove_temp_files_on_signals() removes the registered ones on SIGINT, SIGTERM, SIGHUP or SIGPIPE
// before the default action (so the process still ends by that signal).
#include <filesystem>

namespace a3syn {

//! Installs the handler (once per process; the CLI does it first thing).
void remove_temp_files_on_signals();

//! Registers path for removal on a signal; returns a slot for unregister_temp_file, or -1
//! when the fixed table (256 paths) is full or the path is too long (then the file is only
//! removed by its writer).
int register_temp_file(const std::filesystem::path& path);

//! Registers a folder whose whole tree a signal removes (up to 16 levels deep; its files need
//! not be registered). Same slots and limits as register_temp_file.
int register_temp_dir(const std::filesystem::path& path);

void unregister_temp_file(int slot);

}  // namespace a3syn
