# The pick-and-place experiment (paper, Section IV; issue 20): `lfgen experiment
# configs/pick_place.yaml --out OUT --jobs 2`. The LF curriculum is searched on the LF grid
# (pick_place_grid, Discrete(7)) with DQN + HER (configs/pick_place_lf_agent.yaml); only the
# schema crosses to HF, where DDPG + HER (configs/pick_place_hf_agent.yaml) trains a fresh
# network along it. Both stop on evaluations of their greedy policy (rl/config.h). Every HF run's
# target stops at its threshold or when the run has spent hf.target_steps HF steps, source tasks
# included (censored runs count at that budget); each HF source task stops at its threshold or
# hf.source_steps.
#
# Provisional sizing, not yet run on this code (README, "The pick-and-place experiment"): in LF
# the target is learnt along the floor task first (>= 0.9 after 30k target steps) and not from
# scratch in 200k, at ~1k LF steps/s; in HF the paper's agent learnt the target along the push
# task in ~550-640k HF steps at ~220 steps/s a core, and not from scratch in 1M. At that rate
# one 1M-step run is ~75 core-minutes: 15 runs do not fit 3 hours on 2 cores unless the HF agent
# is cheaper (issue 20, item 5) or most runs stop early at their threshold.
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
