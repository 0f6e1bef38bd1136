# The pick-and-place experiment (paper, Section IV; issue 20): `lfgen experiment
# configs/pick_place.yaml --out OUT --jobs 2`. The LF curriculum is searched on the LF grid
# (pick_place_grid, Discrete(7)) with DQN + HER (configs/pick_place_lf_agent.yaml); only the
# schema crosses to HF, where DDPG + HER (configs/pick_place_hf_agent.yaml) trains a fresh
# network along it. Both stop on evaluations of their greedy policy (rl/config.h). Every HF run's
# target stops at its threshold or when the run has spent hf.target_steps HF steps, source tasks
# included (censored runs count at that budget); each HF source task stops at its threshold or
# hf.source_steps.
#
# Sizing (issue 20, items 5-6; docs/results.md, "The pick-and-place experiment"): in LF the target is
# learnt along the floor task first (>= 0.9 after 30k target steps) and not from scratch in
# 200k, at ~1k LF steps/s; the search's 19 nodes of up to 300k LF steps each took 35 minutes
# with two jobs (3.48M LF steps). In HF, 3 x 128 with held starts (configs/pick_place_hf_agent.yaml)
# learnt the push-first curriculum's target within 100k target steps after a 400k push (seed 3;
# 3 x 256 without held starts needed 1.0M); from scratch at 3 x 256 nothing by 400k. A
# run's budget is 1.5M HF steps, source steps included, so that a scratch run that learns late
# still counts: 15 runs are at most 22.5M HF steps; at ~450-600 HF steps per second a run with
# two running (3 x 128), at most ~6 hours of both cores. Measured (2026-12-24, alone on the
# machine): ~660 HF steps per second a run with two running, the LF search 18 minutes, the
# runs 0.46M-1.2M HF steps each; about 2 h 50 min in all, across two sessions (it resumed from
# its folder). The finished run is results/pick_place/ (tools/archive_experiment.sh: without
# checkpoints; copy it to a folder and run this config on it to get its summary again).
# The previous run (main f012119, 2026-12-23: 3 x 128 without held starts, 1M HF steps a run)
# reached the threshold in no run (docs/results.md has that table and its causes).
spec: ../src/domains/pick_place/pick_place.yaml
seeds: 3
conditions: [scratch, lf_curriculum, lf_curriculum_noisy, handcrafted, random]
handcrafted: ../src/domains/pick_place/handcrafted.json
lf_optimization: once
noise_scale: 1.0
lf:
  algo: her
  agent: pick_place_lf_agent.yaml
  beam: {candidates: 6, width: 2, depth: 2}
  source_steps: 100000
  target_steps: 200000
hf:
  algo: her
  agent: pick_place_hf_agent.yaml
  source_steps: 400000     # per source task, each until its threshold
  target_steps: 1500000    # every run's HF steps, source steps included
  stop_at_threshold: true
