#!/usr/bin/python3
"""Figures of lfgen's reports: an experiment's learning curves (the paper's Fig. 3), or a fidelity
report's scatter of LF against HF steps to threshold.

Experiment: reads DIR/curves.csv (written by `lfgen experiment`: one row per condition and grid
step, with the mean and 95% band over seeds of the HF target's evaluated success rate, for the
stochastic and the greedy policy, against HF steps with each curriculum's source steps as an
offset) and writes a PNG with two panels.

Fidelity (--fidelity): reads DIR/fidelity.json (written by `lfgen fidelity`) and draws each
task's LF against its HF steps to threshold (censored runs at their budget, hollow), and, when
the report has transfer pairs, each pair's LF against its HF cost (steps to the target's
threshold counting the source's), with the targets' scratch values as dashed lines.

Usage: /usr/bin/python3 tools/plot.py DIR -o CURVES.png
       /usr/bin/python3 tools/plot.py DIR -o FIDELITY.png --fidelity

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


def read_text(path: str, what: str) -> str:
    """The UTF-8 text of a regular file of lfgen's, at most MAX_BYTES; `what` names its writer."""
    try:
        st = os.stat(path)
    except OSError as e:
        raise Refused(f"cannot read {show(path)}: {e.strerror}; run `{what}` into that folder "
                      "first")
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
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise Refused(f"{show(path)}: byte {e.start} is not UTF-8 text")


def read_fidelity(path: str) -> dict:
    """The points of a fidelity.json: per task and per transfer pair, (LF, HF, censored)."""
    import json

    try:
        doc = json.loads(read_text(path, "lfgen fidelity"))
    except json.JSONDecodeError as e:
        raise Refused(f"{show(path)}, line {e.lineno}: not JSON ({e.msg}): run `lfgen fidelity` "
                      "again to write it")

    def side(entry, key, censored_at):
        v = entry[key]
        if entry["censored"] or v is None:
            return float(censored_at(entry)), True
        return float(v), False

    try:
        tasks = []
        for t in doc["tasks"]:
            lf, lf_c = side(t["lf"], "steps_to_threshold", lambda e: e["budget"])
            hf, hf_c = side(t["hf"], "steps_to_threshold", lambda e: e["budget"])
            tasks.append((str(t["goal"]), lf, hf, lf_c, hf_c))
        pairs, scratch = [], None
        transfer = doc.get("transfer_agreement")
        if transfer is not None:
            for p in transfer["pairs"]:
                lf, lf_c = side(p["lf"], "steps_to_threshold_with_source",
                                lambda e: e["source_steps"] + e["target_budget"])
                hf, hf_c = side(p["hf"], "steps_to_threshold_with_source",
                                lambda e: e["source_steps"] + e["target_budget"])
                pairs.append((str(p["goal"]), lf, hf, lf_c, hf_c))
            s = transfer["scratch"]
            scratch = tuple(side(s[f], "steps_to_threshold", lambda e: e["budget"])
                            for f in ("lf", "hf"))
        agreement = doc["difficulty_agreement"]
    except (KeyError, TypeError, ValueError) as e:
        raise Refused(f"{show(path)} lacks {show(str(e))} or holds it in another form: it is not "
                      "the fidelity.json lfgen writes")
    if not tasks:
        raise Refused(f"{show(path)} holds no task")
    return {"domain": str(doc.get("domain", "")), "tasks": tasks, "pairs": pairs,
            "scratch": scratch, "rho": agreement, "transfer": transfer}


def check_output(out: str) -> None:
    if os.path.isdir(out):
        raise Refused(f"-o {show(out)} is a folder: name the PNG file to write")
    folder = os.path.dirname(out) or "."
    if not os.path.isdir(folder):
        raise Refused(f"cannot write {show(out)}: its folder {show(folder)} does not exist")


def save(fig, out: str) -> None:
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


def interval(a: dict) -> str:
    def num(v):
        return "undefined" if v is None else f"{v:.2f}"
    return f"rho {num(a['spearman'])} [{num(a['ci95'][0])}, {num(a['ci95'][1])}]"


def draw_fidelity(f: dict, out: str) -> None:
    check_output(out)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    panels = [("tasks", "steps to threshold, from scratch", f["rho"])]
    if f["pairs"]:
        panels.append(("pairs", "steps to the target's threshold after the source "
                       "(source steps counted)", f["transfer"]))
    fig, axes = plt.subplots(1, len(panels), figsize=(6.2 * len(panels), 5.2), squeeze=False)
    goals = sorted({p[0] for p in f["tasks"] + f["pairs"]})
    colors = {g: plt.get_cmap("tab10")(i % 10) for i, g in enumerate(goals)}
    for ax, (key, what, agreement) in zip(axes[0], panels):
        for goal in goals:
            pts = [p for p in f[key] if p[0] == goal]
            done = [p for p in pts if not (p[3] or p[4])]
            cut = [p for p in pts if p[3] or p[4]]
            ax.scatter([p[1] for p in done], [p[2] for p in done], color=colors[goal],
                       label=goal if done else None)
            ax.scatter([p[1] for p in cut], [p[2] for p in cut], facecolors="none",
                       edgecolors=colors[goal], marker="s",
                       label=f"{goal}, censored (at its budget)" if cut else None)
        lo = min(min(p[1], p[2]) for p in f[key])
        hi = max(max(p[1], p[2]) for p in f[key])
        ax.plot([lo, hi], [lo, hi], color="black", lw=0.6, alpha=0.5,
                label="LF = HF (above: LF faster)" if key == "tasks" else "LF = HF")
        if key == "pairs" and f["scratch"]:
            (lf, lf_c), (hf, hf_c) = f["scratch"]
            ax.axvline(lf, color="gray", ls="--", lw=1,
                       label="target from scratch" + (" (LF censored)" if lf_c else ""))
            ax.axhline(hf, color="gray", ls="--", lw=1,
                       label=None if not hf_c else "HF scratch censored")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(f"LF {what}", fontsize=8)
        ax.set_ylabel(f"HF {what}", fontsize=8)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7, loc="best")
        title = "difficulty" if key == "tasks" else "transfer (cost of source + target)"
        ax.set_title(f"{title}: Spearman {interval(agreement)}", fontsize=9)
    fig.suptitle(f"lfgen fidelity: {f['domain']}, LF against HF")
    fig.tight_layout()
    save(fig, out)


def draw(series: dict, out: str) -> None:
    check_output(out)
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
    save(fig, out)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("-o", "--out", required=True)
    ap.add_argument("--fidelity", action="store_true", help="a fidelity report's scatter")
    args = ap.parse_args()
    try:
        if not os.path.isdir(args.dir):
            raise Refused(f"{show(args.dir)} is not a folder: give an experiment's or a fidelity "
                          "report's --out folder")
        if args.fidelity:
            draw_fidelity(read_fidelity(os.path.join(args.dir, "fidelity.json")), args.out)
        else:
            draw(read_curves(os.path.join(args.dir, "curves.csv")), args.out)
    except Refused as e:
        print(f"plot.py: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
