#!/usr/bin/env bash
# Configures (once) and builds what is stale. BUILD_DIR, BUILD_TARGETS and extra CMake flags
# may be given.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${BUILD_DIR:-build}
if [ ! -f "$build_dir/build.ninja" ]; then
  # ccache (when installed) makes rebuilds in fresh checkouts and other variants cheap.
  launcher=()
  command -v ccache >/dev/null 2>&1 && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" "$@" >/dev/null
fi
# The filter may print nothing; the build's own status is the pipeline's (pipefail). (Testing
# PIPESTATUS after `|| true` read true's status, so a failed build used to pass.)
# BUILD_TARGETS (space-separated) builds only those targets and what they need.
read -r -a targets <<<"${BUILD_TARGETS:-}"
target_args=()
((${#targets[@]})) && target_args=(--target "${targets[@]}")
status=0
cmake --build "$build_dir" "${target_args[@]}" -- -j"$(nproc)" |
  { grep -vE '^(\[[0-9]+/[0-9]+\] |ninja: no work to do)' || true; } || status=$?
exit "$status"
