#!/usr/bin/python3
"""Each run's time-to-threshold in summary.json against its trainer's result.json."""
import json, os, sys
out = sys.argv[1]
s = json.load(open(os.path.join(out, "summary.json")))
runs = s["runs"]
bad = 0
items = runs.items() if isinstance(runs, dict) else [(None, r) for r in runs]
n = 0
for cond, rs in items:
    for r in (rs if isinstance(rs, list) else [rs]):
        c = cond or r["condition"]
        run_dir = os.path.join(out, "runs", c, f"seed_{r['seed']}")
        if "race_winner" in r:  # lf_raced: the winner's trainer, plus the race's charges
            run_dir = os.path.join(run_dir, f"candidate_{r['race_winner']}")
        res = json.load(open(os.path.join(run_dir, "result.json")))
        want = res.get("total_steps_to_threshold")
        if want is not None:
            want += r.get("race_overhead_steps", 0)
        got = r.get("time_to_threshold_with_offset", r.get("steps_to_threshold"))
        cens = r.get("censored")
        ok = (want is None and cens) or (want is not None and not cens and got == want)
        n += 1
        bad += not ok
        print(c, r["seed"], "summary", got, "censored" if cens else "", "trainer", want, "OK" if ok else "MISMATCH")
print(f"{n} runs, {bad} mismatches")
sys.exit(1 if bad else 0)
