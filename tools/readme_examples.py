#!/usr/bin/env python3
"""Runs every `a3syn ...` example command of README.md as written, from a fresh clone.

The clone (git clone of the source checkout's HEAD) sits in a temporary folder beside a link
`shared` to the shared data, so the README's `../shared/...` paths resolve as they do beside
a real checkout. `a3syn` / `./a3syn` is the already built binary (./a3syn would build the
clone first). Commands that need a model server or a model file are skipped visibly, and so is everything
that reads ../shared when it is absent; every other command must exit 0.

usage: readme_examples.py --binary A3SYN --source DIR [--shared DIR] [--only SUBSTRING]
"""
import argparse
import os
import re
import shlex
import subprocess
import sys
import tempfile
import time


def examples(readme):
    """(line number, argv) of every a3syn command in the README's sh code blocks."""
    out, block, pending, start = [], False, "", 0
    for n, line in enumerate(readme.splitlines(), 1):
        if line.startswith("```"):
            block = not block and line.strip() in ("```sh", "```bash", "```shell")
            continue
        if not block:
            continue
        if not pending:
            start = n
        text = pending + line
        if text.rstrip().endswith("\\"):
            pending = text.rstrip()[:-1] + " "
            continue
        pending = ""
        argv = shlex.split(text, comments=True)
        # A comment "(exit N)" states an example's expected exit status (default 0).
        expect = re.search(r"#.*\(exit (\d+)\)", text)
        if argv and argv[0] in ("a3syn", "./a3syn"):
            out.append((start, argv, int(expect.group(1)) if expect else 0))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--binary", required=True)
    ap.add_argument("--source", required=True)
    ap.add_argument("--shared", default=None)
    ap.add_argument("--only", default=None, help="run the examples containing this text")
    a = ap.parse_args()
    shared = a.shared or os.path.join(a.source, "..", "shared")
    have_shared = os.path.isdir(os.path.join(shared, "assets"))
    with tempfile.TemporaryDirectory(prefix="a3syn_readme_") as tmp:
        clone = os.path.join(tmp, "a3syn")
        r = subprocess.run(["git", "clone", "--quiet", a.source, clone], capture_output=True,
                           text=True)
        if r.returncode != 0:
            print("SKIPPED: the source is not a git checkout to clone (" + r.stderr.strip() + ")")
            return 0
        if have_shared:
            os.symlink(os.path.abspath(shared), os.path.join(tmp, "shared"))
        with open(os.path.join(clone, "README.md"), encoding="utf-8") as f:
            cmds = examples(f.read())
        if not cmds:
            print("FAIL: no a3syn example found in README.md")
            return 1
        failed, ran, skipped = 0, 0, 0
        for line, argv, expected in cmds:
            shown = " ".join(shlex.quote(x) for x in argv)
            if a.only and a.only not in shown:
                continue
            if any(x.endswith("-url") or x in ("--feature-model", "--clip-model") for x in argv):
                print(f"SKIPPED README.md:{line}: needs a model server or model file: {shown}")
                skipped += 1
                continue
            if not have_shared and any("../shared" in x for x in argv):
                print(f"SKIPPED README.md:{line}: ../shared is absent: {shown}")
                skipped += 1
                continue
            t0 = time.time()
            r = subprocess.run([a.binary] + argv[1:], cwd=clone, capture_output=True, text=True,
                               timeout=900)
            ran += 1
            status = "ok" if r.returncode == expected else f"FAIL (exit {r.returncode})"
            print(f"{status} README.md:{line} ({time.time() - t0:.1f} s): {shown}")
            if r.returncode != expected:
                failed += 1
                print("  stderr: " + r.stderr.strip().replace("\n", "\n          ")[-2000:])
        print(f"{ran} run, {failed} failed, {skipped} skipped")
        return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
