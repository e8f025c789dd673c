#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, clang + ASan + UBSan) in build-fuzz and runs them.
#   scripts/fuzz.sh [TARGET|all] [SECONDS]    TARGET: gltf assimp targets sdf cases (default all, 60 s)
# Seeds: what fuzz_seeds writes, plus ../shared's small GLBs (as they are for gltf, exported by
# assimp as FBX/COLLADA/OBJ/PLY for assimp) and the benchmark cases file when present (copied
# into build-fuzz, never into the repository). The corpus grows across runs in
# build-fuzz/corpus/TARGET; a finding is written to build-fuzz/findings/ and fails the script.
# FUZZ_BUILD_DIR names another build folder; one already configured (CI's sanitizer build of
# the tests and the fuzz targets, configured with -DA3SYN_FUZZ=ON) is used as it is.
set -euo pipefail
cd "$(dirname "$0")/.."
all=(gltf assimp targets sdf cases)
target=${1:-all}
seconds=${2:-60}
if [ "$target" = all ]; then targets=("${all[@]}"); else targets=("$target"); fi
for t in "${targets[@]}"; do
  [[ " ${all[*]} " == *" $t "* ]] || { echo "fuzz: unknown target '$t' (${all[*]})" >&2; exit 2; }
done
build_dir=${FUZZ_BUILD_DIR:-build-fuzz}
if [ ! -f "$build_dir/build.ninja" ]; then
  launcher=()
  command -v ccache >/dev/null 2>&1 && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  CXX=clang++ cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DA3SYN_FUZZ=ON \
    -DA3SYN_BUILD_TESTS=OFF -DA3SYN_BUILD_BENCH=OFF "${launcher[@]}" >/dev/null
fi
cmake --build "$build_dir" --target fuzz_seeds "${targets[@]/#/fuzz_}" -- -j"$(nproc)" |
  { grep -vE '^(\[[0-9]+/[0-9]+\] |ninja: no work to do)' || true; }

seeds="$build_dir/seeds"
rm -rf "$seeds"
shared=${A3SYN_SHARED:-../shared}
small_glbs=()
[ -d "$shared/assets" ] && mapfile -t small_glbs < <(find "$shared/assets" -name '*.glb' -size -300k | sort)
"$build_dir/fuzz/fuzz_seeds" "$seeds" "${small_glbs[@]}"
((${#small_glbs[@]})) && cp "${small_glbs[@]}" "$seeds/gltf/"
[ -f "$shared/benchmark/cases.json" ] && cp "$shared/benchmark/cases.json" "$seeds/cases/shared.json"

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/fuzz/lsan.supp}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
mkdir -p "$build_dir/findings"
failed=()
for t in "${targets[@]}"; do
  corpus="$build_dir/corpus/$t"
  mkdir -p "$corpus"
  echo "fuzz: $t for ${seconds} s"
  # -timeout: one input taking 10 s is a hang; -rss_limit_mb: a reader that allocates what a
  # header claims is a finding long before the machine runs out of memory.
  if ! "$build_dir/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$build_dir/findings/$t-" "$corpus" "$seeds/$t" \
    >"$build_dir/fuzz-$t.log" 2>&1; then
    tail -40 "$build_dir/fuzz-$t.log" >&2
    failed+=("$t")
  fi
  grep -E '^(#[0-9]+.*DONE|stat::number_of_executed_units|stat::peak_rss_mb)' \
    "$build_dir/fuzz-$t.log" | sed "s/^/fuzz: $t: /" || true
done
if ((${#failed[@]})); then
  echo "fuzz: findings in ${failed[*]} (inputs in $build_dir/findings/)" >&2
  exit 1
fi
echo "fuzz: ${targets[*]}: nothing found"
