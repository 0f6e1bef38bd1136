#!/usr/bin/python3
"""The HF (and LF) steps a fidelity report's runs cost: each run stops at its threshold, so a
run's steps are its steps to threshold, or its budget when censored (fidelity.json)."""
import json, sys

def run_steps(r):
    return r["budget"] if r["censored"] else r["steps_to_threshold"]

j = json.load(open(sys.argv[1]))
for f in ("lf", "hf"):
    tasks = sum(run_steps(t[f]) for t in j["tasks"])
    ta = j.get("transfer_agreement")
    target = pairs = 0
    if ta and ta.get("pairs"):
        target = run_steps(ta["scratch"][f])
        for p in ta["pairs"]:
            s = p[f]
            pairs += s["source_steps"] + (s["target_budget"] if s["censored"]
                                          else s["target_steps_to_threshold"])
    print(f"{f}: {tasks + target + pairs} steps ({len(j['tasks'])} tasks {tasks}, "
          f"target {target}, {len(ta['pairs']) if ta and ta.get('pairs') else 0} pairs {pairs})")
