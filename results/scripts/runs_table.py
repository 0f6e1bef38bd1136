#!/usr/bin/python3
"""Markdown table of each HF run's tasks: HF size, steps, reached or censored, last greedy eval."""
import csv, json, os, sys
out = sys.argv[1]
conds = ["scratch", "lf_curriculum", "lf_curriculum_noisy", "handcrafted", "random"]
def k(n):
    return f"{n // 1000}k" if n % 1000 == 0 else str(n)
print("| condition | seed 0 | seed 1 | seed 2 |\n|---|---|---|---|")
for c in conds:
    cells = []
    for s in range(3):
        d = os.path.join(out, "runs", c, f"seed_{s}")
        if not os.path.exists(os.path.join(d, "result.json")):
            cells.append("(running)")
            continue
        r = json.load(open(os.path.join(d, "result.json")))
        cur = json.load(open(os.path.join(d, "hf_curriculum.json")))["tasks"]
        evals = list(csv.DictReader(open(os.path.join(d, "eval.csv"))))
        parts = []
        for i, (t, tr) in enumerate(zip(cur, r["tasks"])):
            ws = t["objects"]["workspace"]
            n = t["objects"]["cubes"]["count"]
            last = [e for e in evals if int(e["task"]) == i]
            g = float(last[-1]["greedy_success_rate"]) if last else float("nan")
            name = "target" if i == len(cur) - 1 else (
                f"{t['goal']} {ws['length']:.2f} x {ws['width']:.2f} x {ws['height']:.2f}" +
                (f" ({n} cubes)" if n > 1 else ""))
            if tr.get("steps_to_threshold") is not None:
                parts.append(f"{name} reached at {k(tr['steps_to_threshold'])}")
            else:
                parts.append(f"{name} {k(tr['steps'])} censored ({g:.2f})")
        cells.append("; ".join(parts) + f" = **{k(r['total_steps_to_threshold']) if r.get('total_steps_to_threshold') is not None else 'censored at ' + k(r['total_steps'])}**")
    print(f"| {c} | " + " | ".join(cells) + " |")
