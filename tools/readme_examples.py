#!/usr/bin/env python3
"""Runs every `a3syn ...` example command of README.md as written, from a fresh clone.

The clone (git clone of the source checkout's HEAD) sits in a temporary folder beside a link
`shared` to the shared data, so the README's `../shared/...` paths resolve as they do beside
a real checkout. `a3syn` / `./a3syn` is the already built binary (./a3syn would build the
clone first). Commands that name a model server (`--comfyui-url`, `--sdapi-url`,
`--verifier-url`) run against the loopback stand-ins of tests/backends/fake_servers.h
(`--fake-servers`, started on the ports the command names: ComfyUI answers with its input
image, the verifier accepts); commands that name model files (`--feature-model`,
`--clip-model`, `--clip-vocab`) get the tiny TorchScript models the build makes
(`--tiny-models`) and CLIP's vocabulary from ../shared/models, copied into the clone under
the names the command uses. Without those, or with a port taken, such a command is skipped
visibly, and so is everything that reads ../shared when it is absent; every other command
must exit with the status its comment states (default 0).

usage: readme_examples.py --binary A3SYN --source DIR [--shared DIR] [--fake-servers EXE]
                          [--tiny-models DIR] [--only SUBSTRING]
"""
import argparse
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import time
from urllib.parse import urlparse

# The stand-in each server flag gets, and the tiny model (or shared file) each model flag gets.
SERVER_FLAGS = {"--comfyui-url": "--comfyui", "--sdapi-url": "--sdapi",
                "--verifier-url": "--openai"}
MODEL_FLAGS = {"--feature-model": "tiny:features_tokens.pt", "--clip-model": "tiny:clip_tiny.pt",
               "--clip-vocab": "shared:models/clip_bpe_simple_vocab_16e6.txt.gz"}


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


def flag_values(argv, flags):
    """(flag, value) of every `--flag value` or `--flag=value` of argv whose flag is in flags."""
    out = []
    for i, x in enumerate(argv):
        name, eq, value = x.partition("=")
        if name in flags:
            if eq:
                out.append((name, value))
            elif i + 1 < len(argv):
                out.append((name, argv[i + 1]))
    return out


def start_servers(exe, argv):
    """The stand-ins for the servers argv names, listening; (process, None) or (None, why)."""
    args = []
    for flag, url in flag_values(argv, SERVER_FLAGS):
        u = urlparse(url)
        if u.hostname not in ("127.0.0.1", "localhost") or not u.port:
            return None, f"{flag} {url} is not a loopback address with a port"
        args += [SERVER_FLAGS[flag], str(u.port)]
    p = subprocess.Popen([exe] + args, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    if p.stdout.readline().strip() != "ready":
        p.kill()
        err = p.communicate()[1].strip()
        return None, "the loopback servers did not start (" + (err or "no message") + ")"
    return p, None


def stop_servers(p):
    if p:
        p.stdin.close()
        try:
            p.wait(timeout=10)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()


def provide_models(argv, clone, tiny, shared):
    """Copies a stand-in for each model file argv names into the clone; None or why not."""
    for flag, name in flag_values(argv, MODEL_FLAGS):
        kind, _, rel = MODEL_FLAGS[flag].partition(":")
        if kind == "tiny":
            if not tiny or not os.path.isfile(os.path.join(tiny, "expected.json")):
                return f"{flag} needs the tiny TorchScript models (a build with libtorch)"
            src = os.path.join(tiny, rel)
        else:
            src = os.path.join(shared, rel)
        if not os.path.isfile(src):
            return f"{flag}: {src} is absent"
        shutil.copyfile(src, os.path.join(clone, name))
    return None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--binary", required=True)
    ap.add_argument("--source", required=True)
    ap.add_argument("--shared", default=None)
    ap.add_argument("--fake-servers", default=None, help="a3syn_fake_model_servers")
    ap.add_argument("--tiny-models", default=None, help="the tiny TorchScript models' folder")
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
            if not have_shared and any("../shared" in x for x in argv):
                print(f"SKIPPED README.md:{line}: ../shared is absent: {shown}")
                skipped += 1
                continue
            why = provide_models(argv, clone, a.tiny_models, shared)
            servers = None
            if not why and flag_values(argv, SERVER_FLAGS):
                if not a.fake_servers:
                    why = "needs a model server (no --fake-servers given)"
                else:
                    servers, why = start_servers(a.fake_servers, argv)
            if why:
                print(f"SKIPPED README.md:{line}: {why}: {shown}")
                skipped += 1
                continue
            t0 = time.time()
            try:
                r = subprocess.run([a.binary] + argv[1:], cwd=clone, capture_output=True,
                                   text=True, timeout=900)
            finally:
                stop_servers(servers)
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
