#pragma once
// Small pieces every subcommand shares: messages that honour --quiet/--verbose, output paths.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands.h"

namespace a3syn::cli {

//! Progress / status line on stderr unless --quiet.
void info(const std::string& line);
//! Detail line on stderr with -v.
void detail(const std::string& line);
//! "a,b,c" as exactly n numbers; InvalidInput naming the flag otherwise.
std::vector<double> parse_numbers(const std::string& text, std::size_t n, const std::string& flag);
//! One output a command may write: the flag that names it, its path (empty: not asked for) and
//! the name endings its format allows (none: a directory).
struct OutputFlag {
  std::string flag;
  std::filesystem::path path;
  std::vector<std::string> extensions;
};

//! Every output checked before any work (core/output_batch.h: writable, right kind, right
//! extension: each output is written in one format, and a name promising another would lie),
//! none naming the same file as another output or an input. With an OutputBatch
//! around the writing, a command's outputs then appear all or none.
void check_outputs(const std::vector<OutputFlag>& outputs,
                   const std::vector<std::filesystem::path>& inputs = {});

//! three.js for the report's 3D viewer: $A3SYN_THREE_DIR, else the npm package that
//! scripts/setup.sh installs under tools/viewer in the source tree.
std::filesystem::path three_js_dir();

//! CLI11 check for a finite number in [min, max]: CLI::Range lets NaN through (every
//! comparison with NaN is false), and inf or 1e308 reach computations that overflow.
CLI::Validator finite_in(double min, double max);

}  // namespace a3syn::cli
