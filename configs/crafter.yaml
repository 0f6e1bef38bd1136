# The default crafter experiment, sized for `make run` on a 2-core machine (about 10 minutes):
# 5 seeds, a reduced beam search, and an HF horizon that scratch can meet. Every HF run covers
# hf.target_steps steps, its source tasks included, and is evaluated 40 times on fixed seeds.
# The paper's protocol is configs/crafter_paper.yaml.
spec: ../src/domains/crafter/crafter.yaml
seeds: 5
conditions: [scratch, lf_curriculum, lf_curriculum_noisy, handcrafted, random]
lf_optimization: per_seed
handcrafted: ../src/domains/crafter/handcrafted.json
noise_scale: 1.0
lf:
  algo: ppo
  beam: {candidates: 6, width: 2, depth: 3}
  source_steps: 200000
  target_steps: 400000
hf:
  algo: ppo
  source_steps: 500000     # per source task, each until its threshold
  target_steps: 1000000    # every run's HF steps, source steps included
  eval: {every: 25000, episodes: 32}
