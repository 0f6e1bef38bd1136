#!/usr/bin/env python3
"""Checks every relative link and anchor of lfgen's documentation (ctest docs_links).

  check_links.py SRC [FILE.md ...]   (default: README.md and docs/*.md)

A Markdown link [text](target) or <img src="target"> whose target is not a URL must name a file
or folder that exists (relative to the linking file), and a #fragment must be a heading of the
file it points into, spelled as GitHub spells heading anchors (lowercase; spaces become
hyphens; punctuation other than hyphens and underscores dropped; a repeated heading gets -1,
-2, ...). Exits 1 listing each broken link with its file and line.
"""
import glob
import os
import re
import sys

LINK = re.compile(r"!?\[(?:[^\]\[]|\[[^\]]*\])*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
IMG = re.compile(r"<img\s[^>]*src=\"([^\"]+)\"")
FENCE = re.compile(r"^\s*```")


def anchors(path):
    seen, out = {}, set()
    in_code = False
    for line in open(path, encoding="utf-8"):
        if FENCE.match(line):
            in_code = not in_code
            continue
        m = re.match(r"^(#{1,6})\s+(.*?)\s*#*\s*$", line)
        if in_code or not m:
            continue
        text = re.sub(r"`([^`]*)`", r"\1", m.group(2))
        text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", text)
        slug = re.sub(r"[^\w\- ]", "", text.strip().lower()).replace(" ", "-")
        n = seen.get(slug, 0)
        seen[slug] = n + 1
        out.add(slug if n == 0 else f"{slug}-{n}")
    return out


def links(path):
    in_code = False
    for no, line in enumerate(open(path, encoding="utf-8"), 1):
        if FENCE.match(line):
            in_code = not in_code
            continue
        if in_code:
            continue
        line = re.sub(r"`[^`]*`", "", line)  # code spans are not links
        for m in list(LINK.finditer(line)) + list(IMG.finditer(line)):
            yield no, m.group(1)


def main():
    src = os.path.abspath(sys.argv[1])
    files = sys.argv[2:] or [os.path.join(src, "README.md"), *sorted(glob.glob(os.path.join(src, "docs", "*.md")))]
    broken, count = [], 0
    for md in files:
        for no, target in links(md):
            if re.match(r"^[a-z][a-z0-9+.-]*:", target):  # https:, mailto:, ...
                continue
            count += 1
            path, _, frag = target.partition("#")
            dest = os.path.normpath(os.path.join(os.path.dirname(md), path)) if path else md
            where = f"{os.path.relpath(md, src)}:{no}: {target}"
            if not os.path.exists(dest):
                broken.append(f"{where}: no such file {os.path.relpath(dest, src)}")
            elif frag and (not dest.endswith(".md") or frag not in anchors(dest)):
                broken.append(f"{where}: no heading with the anchor #{frag} in {os.path.relpath(dest, src)}")
    print(f"{count} relative links checked in {len(files)} files, {len(broken)} broken")
    for b in broken:
        print("BROKEN:", b)
    sys.exit(1 if broken else 0)


if __name__ == "__main__":
    main()
