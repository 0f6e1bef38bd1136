# configs/pick_place.yaml with held starts in LF too (configs/pick_place_lf_held_agent.yaml): the
# LF twin of the HF agent's aid. configs/pick_place.yaml's run found the cause of its result in
# LF's judgement: without held starts LF does not learn the target from scratch in 200k steps,
# so its search ranks every curriculum far above none, while HF with held starts learns scratch
# in ~0.5M. With them the LF target from scratch is learnt to 0.85-0.90 in 200k LF steps (the
# agent file's header). Everything else, HF included, is configs/pick_place.yaml's, so scratch,
# handcrafted and random runs are the same runs as there (same configs and seeds: the same
# result bit for bit); only the LF search and the two conditions that use it differ.
# `lfgen experiment configs/pick_place_lf_held.yaml --out OUT --jobs 2`.
# Measured (2026-12-24, results/pick_place_lf_held/): LF search 18 minutes (19 nodes, 2.91M LF
# steps); its root still short of the threshold (0.675), the curriculum reach -> a 7 x 7 x 2
# pick_and_place -> target; searched / scratch 1.35 [0.88, 1.79], noisy / scratch 1.30 [1.08,
# 1.53], searched / random 0.83 [0.51, 1.35] (docs/results.md has why).
spec: ../src/domains/pick_place/pick_place.yaml
seeds: 3
conditions: [scratch, lf_curriculum, lf_curriculum_noisy, handcrafted, random]
handcrafted: ../src/domains/pick_place/handcrafted.json
lf_optimization: once
noise_scale: 1.0
lf:
  algo: her
  agent: pick_place_lf_held_agent.yaml
  beam: {candidates: 6, width: 2, depth: 2}
  source_steps: 100000
  target_steps: 200000
hf:
  algo: her
  agent: pick_place_hf_agent.yaml
  source_steps: 400000     # per source task, each until its threshold
  target_steps: 1500000    # every run's HF steps, source steps included
  stop_at_threshold: true
