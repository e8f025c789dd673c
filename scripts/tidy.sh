#!/usr/bin/env bash
# clang-tidy with .clang-tidy over the given sources (default: every .cpp under src/ and
# apps/ but one, below) using BUILD_DIR's compile_commands.json, nproc files at a time.
# Exit 1 when it reports anything.
#
# A file found clean is remembered under ${XDG_CACHE_HOME:-$HOME/.cache}/a3syn-tidy by the
# sha256 of clang-tidy's version, .clang-tidy, the extra arguments, the file's compile flags
# and its text as clang preprocesses it with them (comments kept, so a NOLINT counts; the
# checkout's path taken out, so worktrees share the cache): a change to the file, to any
# header it includes or to a flag runs it again. Findings are never cached: they print on
# every run. TIDY_NO_CACHE=1 runs every file.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${BUILD_DIR:-build}
db=$build_dir/compile_commands.json
[ -f "$db" ] || { echo "tidy: $db missing (configure first)" >&2; exit 2; }
given=$#
if ((given)); then files=("$@"); else
  # torch_backends.cpp is left out: clang 14 cannot parse libtorch's headers against GCC 12's
  # libstdc++ (std::vector<c10::IValue> is instantiated while IValue is still incomplete,
  # ATen/core/ivalue_inl.h), so it reports only errors inside those headers, never about our
  # code; GCC builds the file with -Werror.
  mapfile -t files < <(git ls-files -- 'src/*.cpp' 'apps/*.cpp' |
    grep -vx 'src/a3syn/backends/torch_backends.cpp')
fi
cache=${XDG_CACHE_HOME:-$HOME/.cache}/a3syn-tidy
mkdir -p "$cache"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# One job line per file: index, file, its compile directory and the command that
# preprocesses it (the compile command run by clang++ with -E -C in place of -c/-o). Of the
# default files, those this configuration does not build (torch_unavailable.cpp beside
# A3SYN_TORCH=ON) are left out; a file named on the command line must be built.
python3 - "$db" "$work/jobs" "$given" "${files[@]}" <<'EOF' || exit 2
import json, os, shlex, sys
db, jobs, given, files = sys.argv[1], sys.argv[2], sys.argv[3] != "0", sys.argv[4:]
entries = {os.path.realpath(os.path.join(e["directory"], e["file"])): e
           for e in json.load(open(db))}
with open(jobs, "w") as out:
    i = 0
    for f in files:
        e = entries.get(os.path.realpath(f))
        if e is None and not given:
            continue
        if e is None:
            sys.exit(f"tidy: {f} is not in {db} (not a built source, or configure again)")
        args = shlex.split(e["command"]) if "command" in e else e["arguments"]
        pp, skip = ["clang++", "-Wno-unknown-warning-option"], False
        for a in args[1:]:
            if skip: skip = False
            elif a == "-o": skip = True
            elif a != "-c": pp.append(a)
        pp += ["-E", "-C"]
        print(i, f, e["directory"], shlex.join(pp), sep="\t", file=out)
        i += 1
EOF

# The build's GCC-only warning flags (-Wno-maybe-uninitialized, -Wno-restrict) are unknown to
# clang; that is not a finding.
export TIDY_EXTRA=--extra-arg=-Wno-unknown-warning-option
TIDY_VERSION=$(clang-tidy --version)
export TIDY_VERSION TIDY_CACHE=$cache TIDY_WORK=$work TIDY_BUILD=$build_dir TIDY_ROOT=$PWD
export TIDY_NO_CACHE=${TIDY_NO_CACHE:-0}
tidy_one() {
  local i f dir pp key rc=0
  IFS=$'\t' read -r i f dir pp <<<"$1"
  key=$({
    printf '%s\n' "$TIDY_VERSION" "$TIDY_EXTRA" "$pp"
    cat .clang-tidy "$f"
    (cd "$dir" && eval "$pp" 2>&1) || echo "preprocessing failed"
  } | sed "s|$TIDY_ROOT|.|g" | sha256sum | cut -d' ' -f1)
  if [ "$TIDY_NO_CACHE" != 1 ] && [ -f "$TIDY_CACHE/$key" ]; then
    touch "$TIDY_WORK/$i.cached"
    return 0
  fi
  clang-tidy -p "$TIDY_BUILD" --quiet "$TIDY_EXTRA" "$f" >"$TIDY_WORK/$i.log" 2>/dev/null || rc=$?
  grep -E '(warning|error):' "$TIDY_WORK/$i.log" >"$TIDY_WORK/$i.out" || true
  if [ ! -s "$TIDY_WORK/$i.out" ]; then
    if ((rc)); then
      echo "$f: error: clang-tidy exited $rc without a finding" >"$TIDY_WORK/$i.out"
    else
      touch "$TIDY_CACHE/$key"
    fi
  fi
}
export -f tidy_one
xargs -d '\n' -n 1 -P "$(nproc)" bash -c 'tidy_one "$1"' _ <"$work/jobs"

# In the files' order; a finding in a header shows once, not once for each file including it.
count=$(wc -l <"$work/jobs")
out=$(for ((i = 0; i < count; ++i)); do
  if [ -f "$work/$i.out" ]; then cat "$work/$i.out"; fi
done | awk '!seen[$0]++')
cached=$(find "$work" -name '*.cached' | wc -l)
if [ -n "$out" ]; then
  echo "$out"
  echo "tidy: $(echo "$out" | wc -l) findings in $count files ($cached clean from the cache)"
  exit 1
fi
echo "tidy: $count files clean ($cached from the cache)"
