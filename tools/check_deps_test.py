#!/usr/bin/env python3
"""check_deps.py must pass a tree whose arrows point down and fail one with an arrow up."""
import pathlib
import subprocess
import sys
import tempfile

SCRIPT = pathlib.Path(__file__).with_name("check_deps.py")


def run(files):
    with tempfile.TemporaryDirectory() as d:
        root = pathlib.Path(d)
        for rel, text in files.items():
            p = root / rel
            p.parent.mkdir(parents=True, exist_ok=True)
            p.write_text(text)
        r = subprocess.run([sys.executable, str(SCRIPT), str(root)], capture_output=True, text=True)
        return r.returncode, r.stdout


def main():
    down = {
        "src/a3syn/core/a.h": "#pragma once\n",
        "src/a3syn/optim/b.h": '#include "a3syn/core/a.h"\n#include "a3syn/optim/c.h"\n',
        "src/a3syn/optim/CMakeLists.txt": "target_link_libraries(a3syn_optim PUBLIC a3syn_core)\n",
    }
    cases = [
        ("down", down, 0, None),
        ("include up", {**down, "src/a3syn/core/d.cpp": '#include "a3syn/optim/b.h"\n'}, 1,
         "core includes a3syn/optim/b.h"),
        ("sideways", {**down, "src/a3syn/render/e.cpp": '#include "a3syn/scene/f.h"\n'}, 1,
         "render includes a3syn/scene/f.h"),
        ("link up", {**down, "src/a3syn/asset/CMakeLists.txt":
                     "target_link_libraries(a3syn_asset\n  PUBLIC a3syn_core a3syn_rig)\n"}, 1,
         "a3syn_asset links a3syn_rig"),
        ("apps", {**down, "src/a3syn/rig/g.cpp": '#include "apps/a3syn/commands.h"\n'}, 1,
         "includes apps/"),
    ]
    failed = 0
    for name, files, want_rc, want_text in cases:
        rc, out = run(files)
        if rc != want_rc or (want_text and want_text not in out):
            print(f"FAIL {name}: rc {rc} (want {want_rc})\n{out}")
            failed += 1
        else:
            print(f"ok   {name}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
