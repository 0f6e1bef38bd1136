# Issue 38's crafter experiment: make run's budgets (configs/crafter.yaml), 10 seeds, every LF
# search per seed, the paper's conditions beside the HF-aware ones:
#   lf_priced        the LF search priced in predicted HF steps, "no curriculum" a possible answer;
#                    its cost model is fitted on load from the shipped fidelity report
#                    (docs/fidelity/crafter: 30 tasks drawn by the report's own seed, apart from
#                    the experiment's searches, and 12 transfer pairs; its HF runs are the
#                    evidence a user pays once for the domain)
#   lf_raced         scratch and the search's best 3 curricula raced in HF (experiment/race.h)
#   teacher_lf/_uniform  one HF run drawing its tasks by learning progress (rl/teacher.h)
# `lfgen experiment configs/crafter_hf_aware.yaml --out runs/crafter_hf_aware --jobs 2`: 56 min
# here beside other runs (2026-12-25; the 20 LF searches 35 min, the 80 HF runs 21 min);
# results/crafter_hf_aware/ and docs/results.md ("Curricula that HF chooses") have what it shows.
spec: ../src/domains/crafter/crafter.yaml
seeds: 10
conditions: [scratch, lf_curriculum, lf_priced, lf_raced, teacher_lf, teacher_uniform, random,
             handcrafted]
lf_optimization: per_seed
handcrafted: ../src/domains/crafter/handcrafted.json
cost_model: ../docs/fidelity/crafter/fidelity.json
race: {candidates: 3, rung_steps: 50000, eta: 2}
teacher: {sources: 3, window: 40, epsilon: 0.2}
lf:
  algo: ppo
  beam: {candidates: 6, width: 2, depth: 3}
  source_steps: 200000
  target_steps: 400000
hf:
  algo: ppo
  source_steps: 500000
  target_steps: 1000000
  eval: {every: 25000, episodes: 32}
