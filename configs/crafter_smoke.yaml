# A seconds-long copy of configs/crafter.yaml that goes through every path of the experiment
# (LF search, exact and noisy transfer, handcrafted and random curricula, HF PPO, metrics,
# summary, plot) without learning anything: 1 seed, beam 2 / 1 / 1, LF 8k / 16k steps, HF 8k
# steps per source task and 24k per run. The documentation's tests run it for configs/crafter.yaml.
spec: ../src/domains/crafter/crafter.yaml
seeds: 1
conditions: [scratch, lf_curriculum, lf_curriculum_noisy, handcrafted, random]
handcrafted: ../src/domains/crafter/handcrafted.json
lf:
  beam: {candidates: 2, width: 1, depth: 1}
  source_steps: 8192
  target_steps: 16384
hf:
  source_steps: 8192
  target_steps: 24576
  eval: {every: 8192, episodes: 4}
