#!/usr/bin/env python3
"""Checks that module dependencies point down DESIGN.md section 3's order.

Every `#include "a3syn/<module>/..."` in src/a3syn/<module>/ and every a3syn_* library a
module's CMakeLists.txt links must name a module of a lower rank, or the module itself.
Modules of one rank (scene, render, examples; backends, bench) do not include each other.
apps/ is the top and may include anything; nothing under src/ may include apps/.
Exits 1 and prints one line per upward (or sideways) arrow.
"""
import pathlib
import re
import sys

ORDER = [
    ["core"],
    ["asset"],
    ["rig"],
    ["scene", "render", "examples"],
    ["corr"],
    ["optim"],
    ["pipeline"],
    ["backends", "bench"],
]
RANK = {m: r for r, group in enumerate(ORDER) for m in group}
# Library targets of each module (CMake names, a3syn_<module> unless listed).
TARGET_MODULE = {"a3syn_bench_harness": "bench"}

INCLUDE = re.compile(r'^\s*#\s*include\s*[<"](a3syn/([a-z_]+)/[^>"]+)[>"]')
LINK = re.compile(r"target_link_libraries\s*\(\s*(\S+)([^)]*)\)", re.S)


def module_of_target(name):
    if name in TARGET_MODULE:
        return TARGET_MODULE[name]
    if name.startswith("a3syn_") and name[6:] in RANK:
        return name[6:]
    return None


def allowed(src, dst):
    return src == dst or RANK[dst] < RANK[src]


def check(root):
    errors = []
    src_root = root / "src" / "a3syn"
    for path in sorted(src_root.rglob("*")):
        if path.suffix not in (".h", ".cpp", ".hpp"):
            continue
        module = path.relative_to(src_root).parts[0]
        if module not in RANK:
            errors.append(f"{path.relative_to(root)}: module '{module}' is not in the order")
            continue
        for n, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
            m = INCLUDE.match(line)
            if not m:
                if re.match(r'^\s*#\s*include\s*"[^"]*apps/', line):
                    errors.append(f"{path.relative_to(root)}:{n}: includes apps/")
                continue
            dst = m.group(2)
            if dst not in RANK:
                errors.append(f"{path.relative_to(root)}:{n}: includes unknown module '{dst}'")
            elif not allowed(module, dst):
                errors.append(f"{path.relative_to(root)}:{n}: {module} includes {m.group(1)} "
                              f"({dst} is not below {module})")
    for cmake in sorted(src_root.glob("*/CMakeLists.txt")):
        module = cmake.parent.name
        if module not in RANK:
            continue
        for m in LINK.finditer(cmake.read_text()):
            if module_of_target(m.group(1)) != module:
                continue
            for dep in m.group(2).split():
                dst = module_of_target(dep)
                if dst is not None and not allowed(module, dst):
                    errors.append(f"{cmake.relative_to(root)}: {m.group(1)} links {dep} "
                                  f"({dst} is not below {module})")
    return errors


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).parent.parent)
    errors = check(root.resolve())
    for e in errors:
        print(f"check_deps: {e}")
    if errors:
        print(f"check_deps: {len(errors)} dependencies point up (order: " +
              " < ".join("/".join(g) for g in ORDER) + " < apps)")
        return 1
    print("check_deps: every module dependency points down")
    return 0


if __name__ == "__main__":
    sys.exit(main())
