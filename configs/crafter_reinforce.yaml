# The paper's agent in HF: REINFORCE as the reference implementation had it (one hidden layer of
# 16, RMSProp, epsilon-greedy; rl/config.h), in the regime where learning the HF target from
# scratch is expensive (the reference took ~1e8 HF steps). The LF search is the default one (PPO
# on the LF grid: only the schema crosses to HF). 5 seeds; every HF run covers 3e7 HF steps,
# its source tasks included.
spec: ../src/domains/crafter/crafter.yaml
seeds: 5
conditions: [scratch, lf_curriculum, lf_curriculum_noisy, random]
lf_optimization: per_seed
noise_scale: 1.0
lf:
  algo: ppo
  beam: {candidates: 6, width: 2, depth: 3}
  source_steps: 200000
  target_steps: 400000
hf:
  algo: reinforce
  source_steps: 5000000    # per source task, each until its threshold
  target_steps: 30000000   # every run's HF steps, source steps included
  eval: {every: 750000, episodes: 32}
