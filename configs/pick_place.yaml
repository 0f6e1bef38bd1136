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
# 200k, at ~1k LF steps/s; the search's 19 nodes of up to 300k LF steps each are at most ~1.5
# core-hours. In HF, 3 x 128 (configs/pick_place_hf_agent.yaml) runs ~590 HF steps per
# core-second on the idle machine (a gradient step 3.1 ms, 0.4 of them per HF step, an action
# 0.39 ms); the paper's agent learnt the target along the push task in ~550-640k HF steps on the
# earlier arm and not from scratch in 1M. 15 runs of at most 1M HF steps are at most ~3.5 hours
# of both cores, more than one session holds beside other work: the run goes on in the
# background across sessions and resumes from its folder (checkpoints every 50k HF steps).
# Measured (main f012119, 2026-12-23): the LF search 3.48M LF steps, 35 minutes with two jobs;
# the 15 HF runs about 4.5 hours of both cores, 450-690 HF steps per second a run with two
# running; no run reached the HF threshold (docs/results.md has the table and the causes).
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
  target_steps: 1000000    # every run's HF steps, source steps included
  stop_at_threshold: true
