#pragma once
// Temporary files that a signal must not leave behind: write_file_atomic registers each
// temporary while it exists, and the handler installed by remove_temp_files_on_signals()
// unlinks the registered ones on SIGINT, SIGTERM or SIGHUP before the default action (so the
// process still ends by that signal).
#include <filesystem>

namespace a3syn {

//! Installs the handler (once per process; the CLI does it first thing).
void remove_temp_files_on_signals();

//! Registers path for removal on a signal; returns a slot for unregister_temp_file, or -1
//! when the fixed table (256 paths) is full or the path is too long (then the file is only
//! removed by its writer).
int register_temp_file(const std::filesystem::path& path);
void unregister_temp_file(int slot);

}  // namespace a3syn
