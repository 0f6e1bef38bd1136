#!/usr/bin/python3
"""Per-run status of an lfgen experiment folder: tasks, last greedy evaluations, result."""
import csv, json, os, sys
out = sys.argv[1]
for cond in ["scratch", "lf_curriculum", "lf_curriculum_noisy", "handcrafted", "random"]:
    for s in range(5):
        d = os.path.join(out, "runs", cond, f"seed_{s}")
        if not os.path.isdir(d):
            continue
        res = os.path.join(d, "result.json")
        line = f"{cond:20s} seed {s}: "
        if os.path.exists(res):
            r = json.load(open(res))
            tasks = ", ".join(f"{t['steps']}{'' if t.get('steps_to_threshold') is not None else ' (censored)'}" for t in r["tasks"])
            line += f"DONE tasks [{tasks}] total_to_threshold {r.get('total_steps_to_threshold')} final {r['final_success_rate']:.2f}"
        else:
            ev = os.path.join(d, "eval.csv")
            rows = list(csv.DictReader(open(ev))) if os.path.exists(ev) else []
            if rows:
                last = rows[-6:]
                line += "task {} step {} greedy {}".format(last[-1]["task"], last[-1]["task_step"],
                    " ".join(f"{float(x['greedy_success_rate']):.2f}" for x in last))
            else:
                line += "started"
        print(line)
