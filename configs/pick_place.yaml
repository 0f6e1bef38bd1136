# The pick-and-place experiment (paper, Section IV), sized for about an hour on a 2-core machine
# (`lfgen experiment configs/pick_place.yaml --out OUT --jobs 2`): the LF curriculum is searched
# on the LF grid (pick_place_grid, Discrete(7) actions) with PPO; only the schema (the task
# sequence) crosses to HF, where DDPG + HER (configs/pick_place_hf_agent.yaml) trains a fresh
# network along it. Every HF run covers hf.target_steps steps, its source tasks included; each
# source task stops at the stop criterion (HF: 40 episodes, success > 0.85 over the last 10 and
# 40) or at hf.source_steps. The paper's protocol (10 seeds, beam 15 / 4 / 3) is far beyond an
# hour here: HF pick-and-place needs ~1e5-1e6 HER steps (README, "Off-policy agent").
spec: ../src/domains/pick_place/pick_place.yaml
seeds: 3
conditions: [scratch, lf_curriculum, lf_curriculum_noisy, random]
lf_optimization: per_seed
noise_scale: 1.0
lf:
  algo: ppo
  beam: {candidates: 4, width: 2, depth: 2}
  source_steps: 100000
  target_steps: 300000
hf:
  algo: her
  agent: pick_place_hf_agent.yaml
  source_steps: 30000      # per source task, each until its threshold
  target_steps: 100000     # every run's HF steps, source steps included
  eval: {every: 5000, episodes: 20}
