# The pick-and-place experiment (paper, Section IV), sized for about an hour on this 2-core
# machine (`lfgen experiment configs/pick_place.yaml --out OUT --jobs 2`; README, "The
# pick-and-place experiment"). The LF curriculum is searched on the LF grid (pick_place_grid,
# Discrete(7) actions) with PPO: only the schema (the task sequence) crosses to HF, where
# DDPG + HER (configs/pick_place_hf_agent.yaml) trains a fresh network along it. Every HF run
# covers hf.target_steps steps, its source tasks included; each source task stops at the stop
# criterion (HF: 40 episodes, success > 0.85 over the last 10 and 40) or at hf.source_steps.
#
# Sizing: one LF search for all seeds (19 nodes of up to 0.3M + 1M LF steps, ~45k LF steps/s:
# ~10 minutes on one core); 12 HF runs of 100k steps at ~700 steps per CPU-second (3 x 64
# networks): ~30 core-minutes. PPO alone does not learn the LF target in 3M steps (success 0);
# after pick 2x2x2 -> pick_and_place 3x3x2 it reaches 0.07 in 1M, so the search ranks its
# unreached candidates by that success (curriculum/beam_search.h). The paper's protocol (10
# seeds, beam 15 / 4 / 3) is well beyond an hour here.
spec: ../src/domains/pick_place/pick_place.yaml
seeds: 3
conditions: [scratch, lf_curriculum, lf_curriculum_noisy, random]
lf_optimization: once
noise_scale: 1.0
lf:
  algo: ppo
  beam: {candidates: 6, width: 2, depth: 2}
  source_steps: 300000
  target_steps: 1000000
hf:
  algo: her
  agent: pick_place_hf_agent.yaml
  source_steps: 30000      # per source task, each until its threshold
  target_steps: 100000     # every run's HF steps, source steps included
  eval: {every: 5000, episodes: 20}
