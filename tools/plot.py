#!/usr/bin/python3
"""Learning-curve figure of an lfgen experiment (the paper's Fig. 3).

Reads DIR/curves.csv (written by `lfgen experiment`: one row per condition and grid step, with
the mean and 95% band over seeds of the HF target's evaluated success rate, for the stochastic
and the greedy policy, against HF steps with each curriculum's source steps as an offset) and
writes a PNG with two panels.

Usage: /usr/bin/python3 tools/plot.py DIR -o CURVES.png

A damaged curves.csv or an output that cannot be written is one line on stderr, "plot.py: ...",
and exit status 2; the picture is written to CURVES.png.tmp and renamed, so that an existing
one stays whole when the write fails.
"""
import argparse
import csv
import io
import math
import os
import stat
import sys

COLUMNS = ("condition", "step", "success_mean", "success_low", "success_high", "greedy_mean",
           "greedy_low", "greedy_high")
MAX_BYTES = 64 << 20  # as lfgen reads its inputs (base/files.h)


class Refused(Exception):
    """A problem with the user's files: one line, exit status 2."""


def show(text: str) -> str:
    """`text` for a message: printable, each other character escaped, at most 200 of them."""
    out = "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)
    return out if len(out) <= 200 else out[:200] + "..."


def read_curves(path: str) -> dict:
    try:
        st = os.stat(path)
    except OSError as e:
        raise Refused(f"cannot read {show(path)}: {e.strerror}; run `lfgen experiment` into "
                      "that folder first")
    if not stat.S_ISREG(st.st_mode):
        raise Refused(f"{show(path)} is not a regular file")
    if st.st_size > MAX_BYTES:
        raise Refused(f"{show(path)} holds {st.st_size} bytes, more than the {MAX_BYTES} plot.py "
                      "reads: is it the right file?")
    try:
        with open(path, "rb") as f:
            data = f.read(MAX_BYTES + 1)
    except OSError as e:
        raise Refused(f"cannot read {show(path)}: {e.strerror}")
    nul = data.find(b"\0")
    if nul >= 0:
        raise Refused(f"{show(path)} holds a NUL byte at offset {nul}: it is not the curves.csv "
                      "lfgen writes")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise Refused(f"{show(path)}: byte {e.start} is not UTF-8 text")
    rows = list(csv.reader(io.StringIO(text, newline="")))
    if not rows:
        raise Refused(f"{show(path)} is empty: run `lfgen experiment` again to write it")
    header = rows[0]
    missing = [c for c in COLUMNS if c not in header]
    if missing:
        raise Refused(f"{show(path)} has no column {', '.join(missing)} in its first line: it is "
                      "not the curves.csv lfgen writes")
    index = {c: header.index(c) for c in COLUMNS}
    series = {}
    for line, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            raise Refused(f"{show(path)}, line {line}: {len(row)} cells, the header has "
                          f"{len(header)}")
        s = series.setdefault(row[index["condition"]], {c: [] for c in COLUMNS[1:]})
        for c in COLUMNS[1:]:
            cell = row[index[c]]
            try:
                v = float(cell)
            except ValueError:
                raise Refused(f"{show(path)}, line {line}: {c} {show(repr(cell))} is not a number")
            if math.isinf(v):
                raise Refused(f"{show(path)}, line {line}: {c} is infinite")
            s[c].append(v)
    if not series:
        raise Refused(f"{show(path)} holds no curve (a header and no rows)")
    return series


def draw(series: dict, out: str) -> None:
    if os.path.isdir(out):
        raise Refused(f"-o {show(out)} is a folder: name the PNG file to write")
    folder = os.path.dirname(out) or "."
    if not os.path.isdir(folder):
        raise Refused(f"cannot write {show(out)}: its folder {show(folder)} does not exist")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    for name, s in series.items():
        x = s["step"]
        for ax, key in zip(axes, ("success", "greedy")):
            line, = ax.plot(x, s[key + "_mean"], label=name)
            ax.fill_between(x, s[key + "_low"], s[key + "_high"], alpha=0.2, color=line.get_color())
    axes[0].set_ylabel("evaluated success rate (stochastic policy)")
    axes[1].set_ylabel("evaluated success rate (greedy policy)")
    for ax in axes:
        ax.set_xlabel("HF steps (curricula offset by their source-task steps)")
        ax.grid(alpha=0.3)
        ax.set_ylim(-0.02, 1.02)
    axes[0].legend(loc="lower right")
    fig.suptitle("HF target task: mean and 95% CI over seeds")
    fig.tight_layout()
    tmp = out + ".tmp"
    try:
        with open(tmp, "wb") as f:
            fig.savefig(f, dpi=110, format="png")
        os.replace(tmp, out)
    except OSError as e:
        try:
            os.remove(tmp)
        except OSError:
            pass
        why = "the write failed; is the disk full?" if e.errno == 28 else e.strerror
        raise Refused(f"cannot write {show(out)}: {why}")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("-o", "--out", required=True)
    args = ap.parse_args()
    try:
        if not os.path.isdir(args.dir):
            raise Refused(f"{show(args.dir)} is not a folder: give an experiment's --out folder")
        draw(read_curves(os.path.join(args.dir, "curves.csv")), args.out)
    except Refused as e:
        print(f"plot.py: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
