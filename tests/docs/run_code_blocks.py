#!/usr/bin/env python3
"""Runs the code blocks of lfgen's documentation as a reader would paste them (ctest
docs_code_blocks).

  run_code_blocks.py --source SRC --build BUILD [FILE.md ...]   (default: README.md, docs/*.md)

Every ```sh and ```python block runs, verbatim, from a scratch folder that holds links to the
source tree's folders (src, configs, examples, python, scripts, tools, tests) and `build` -> BUILD,
so that the blocks' relative paths work and what they write stays out of the tree. Blocks of one
file run in order; its python blocks share one interpreter (a tour: a later block uses the names
an earlier one made), with PYTHONPATH=build/python. Other blocks (yaml, jsonc, cpp, output) are
not run.

A block may be marked by HTML comments on the lines just before it (invisible on GitHub):
  <!-- doc-test: skip REASON -->        not run; REASON says why (it installs into the system,
                                        it is the test suite itself, it runs for hours)
  <!-- doc-test: replace OLD => NEW --> run with OLD replaced by NEW: small budgets; the text
                                        OLD must occur in the block (else the marker is stale)
Exits 1 naming the file, the block's line and its output when a block fails.
"""
import argparse
import glob
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

FENCE = re.compile(r"^```(\w*)\s*$")
MARK = re.compile(r"^<!--\s*doc-test:\s*(skip|replace)\s*(.*?)\s*-->\s*$")
LINKED = ("src", "configs", "examples", "python", "scripts", "tools", "tests")


def blocks(path):
    """(line, language, text, marks) of each fenced block of a Markdown file."""
    out, marks, lines = [], [], open(path, encoding="utf-8").read().splitlines()
    i = 0
    while i < len(lines):
        m = MARK.match(lines[i])
        f = FENCE.match(lines[i])
        if m:
            marks.append((m.group(1), m.group(2)))
        elif f:
            start, body = i + 1, []
            i += 1
            while i < len(lines) and not lines[i].startswith("```"):
                body.append(lines[i])
                i += 1
            out.append((start, f.group(1), "\n".join(body) + "\n", marks))
            marks = []
        elif lines[i].strip():
            marks = []
        i += 1
    return out


def prepared(path, line, text, marks):
    """The block's text with its replacements, or None when it is skipped."""
    for kind, arg in marks:
        if kind == "skip":
            if not arg:
                sys.exit(f"{path}:{line}: a skip marker needs a reason")
            return None
        old, sep, new = arg.partition(" => ")
        if not sep or old not in text:
            sys.exit(f"{path}:{line}: replace marker {arg!r}: the block has no {old!r}")
        text = text.replace(old, new)
    return text


PY_DRIVER = r"""
import json, sys, traceback
g = {"__name__": "__main__"}
for b in json.load(open(sys.argv[1])):
    print(f"== block at line {b['line']}", flush=True)
    try:
        exec(compile(b["text"], f"{b['file']}:{b['line']}", "exec"), g)
    except BaseException:
        traceback.print_exc()
        print(f"FAILED: python block at {b['file']}:{b['line']}")
        sys.exit(1)
"""


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--source", required=True)
    p.add_argument("--build", required=True)
    p.add_argument("--python", default="/usr/bin/python3")
    p.add_argument("--timeout", type=int, default=600, help="seconds for one file's blocks")
    p.add_argument("files", nargs="*")
    a = p.parse_args()
    src = os.path.abspath(a.source)
    files = a.files or [os.path.join(src, "README.md"), *sorted(glob.glob(os.path.join(src, "docs", "*.md")))]
    failed, ran, skipped = [], 0, 0
    for md in files:
        rel = os.path.relpath(md, src)
        work = tempfile.mkdtemp(prefix="lfgen-doc-")
        for d in LINKED:
            if os.path.exists(os.path.join(src, d)):
                os.symlink(os.path.join(src, d), os.path.join(work, d))
        os.symlink(os.path.abspath(a.build), os.path.join(work, "build"))
        env = dict(os.environ, PYTHONPATH=os.path.join(work, "build", "python"))
        py = []
        for line, lang, text, marks in blocks(md):
            if lang not in ("sh", "bash", "python"):
                continue
            text = prepared(rel, line, text, marks)
            if text is None:
                skipped += 1
                continue
            ran += 1
            if lang == "python":
                py.append({"file": rel, "line": line, "text": text})
                continue
            t0 = time.time()
            r = subprocess.run(["bash", "-e", "-o", "pipefail", "-c", text], cwd=work, env=env,
                               capture_output=True, text=True, timeout=a.timeout)
            print(f"{rel}:{line}: sh, {time.time() - t0:.1f} s, exit {r.returncode}")
            if r.returncode != 0:
                failed.append(f"{rel}:{line} (sh)\n{text}\n--- output\n{r.stdout[-3000:]}{r.stderr[-3000:]}")
        if py:
            spec = os.path.join(work, ".blocks.json")
            with open(spec, "w") as f:
                json.dump(py, f)
            t0 = time.time()
            r = subprocess.run([a.python, "-c", PY_DRIVER, spec], cwd=work, env=env,
                               capture_output=True, text=True, timeout=a.timeout)
            print(f"{rel}: {len(py)} python blocks, {time.time() - t0:.1f} s, exit {r.returncode}")
            if r.returncode != 0:
                failed.append(f"{rel} (python)\n--- output\n{r.stdout[-3000:]}{r.stderr[-3000:]}")
        shutil.rmtree(work, ignore_errors=True)
    print(f"{ran} blocks run, {skipped} skipped (marked), {len(failed)} failed")
    for f in failed:
        print("\nFAILED:", f)
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
