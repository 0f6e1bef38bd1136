# A minute-long copy of configs/pick_place.yaml that goes through every path of the pipeline
# (LF search with DQN + HER, exact and noisy transfer, handcrafted and random curricula,
# DDPG + HER in HF, the evaluation criterion, metrics, summary, plot) without learning anything:
# 1 seed, beam 2 / 1 / 1, LF 20k / 40k steps, HF 1k steps per source task and 3k per run.
spec: ../src/domains/pick_place/pick_place.yaml
seeds: 1
conditions: [scratch, lf_curriculum, lf_curriculum_noisy, handcrafted, random]
handcrafted: ../src/domains/pick_place/handcrafted.json
lf_optimization: per_seed
noise_scale: 1.0
lf:
  algo: her
  agent: pick_place_lf_agent.yaml
  beam: {candidates: 2, width: 1, depth: 1}
  source_steps: 20000
  target_steps: 40000
hf:
  algo: her
  agent: pick_place_hf_agent.yaml
  source_steps: 1000
  target_steps: 3000
  stop_at_threshold: true
