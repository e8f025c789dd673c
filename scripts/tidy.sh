#!/usr/bin/env bash
# clang-tidy with .clang-tidy over the given sources (default: every .cpp under src/ and
# apps/) using BUILD_DIR's compile_commands.json. Exit 1 when it reports anything.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${BUILD_DIR:-build}
[ -f "$build_dir/compile_commands.json" ] || { echo "tidy: $build_dir/compile_commands.json missing (configure first)" >&2; exit 2; }
if (($#)); then files=("$@"); else mapfile -t files < <(git ls-files -- 'src/*.cpp' 'apps/*.cpp'); fi
# The build's GCC-only warning flags (-Wno-maybe-uninitialized, -Wno-restrict) are unknown to
# clang; that is not a finding.
out=$(clang-tidy -p "$build_dir" --quiet --extra-arg=-Wno-unknown-warning-option "${files[@]}" \
  2>/dev/null | grep -E '(warning|error):' || true)
if [ -n "$out" ]; then
  echo "$out"
  echo "tidy: $(echo "$out" | wc -l) findings in ${#files[@]} files"
  exit 1
fi
echo "tidy: ${#files[@]} files clean"
