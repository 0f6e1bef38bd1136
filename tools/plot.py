#!/usr/bin/python3
"""Learning-curve figure of an lfgen experiment (the paper's Fig. 3).

Reads DIR/curves.csv (written by `lfgen experiment`: one row per condition and grid step, with
the mean and 95% band over seeds of the HF target's evaluated success rate, for the stochastic
and the greedy policy, against HF steps with each curriculum's source steps as an offset) and
writes a PNG with two panels.

Usage: /usr/bin/python3 tools/plot.py DIR -o CURVES.png
"""
import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("-o", "--out", required=True)
    args = ap.parse_args()
    path = os.path.join(args.dir, "curves.csv")
    if not os.path.isfile(path):
        print(f"plot.py: {path} does not exist: run `lfgen experiment` into {args.dir} first",
              file=sys.stderr)
        return 2
    series = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            s = series.setdefault(row["condition"], {k: [] for k in row if k != "condition"})
            for k, v in row.items():
                if k != "condition":
                    s[k].append(float(v))
    if not series:
        print(f"plot.py: {path} holds no curve", file=sys.stderr)
        return 2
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
    fig.savefig(args.out, dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
