# The default crafter experiment, sized for `make run` on a 2-core machine (about 15 minutes):
# 5 seeds, a reduced beam search, and HF budgets that scratch can meet. The paper's protocol is
# configs/crafter_paper.yaml.
spec: ../src/domainsÿÿÿç/crafter/crafter.yaml
seeds: 2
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
  source_steps: 500000
  target_steps: 2000000
