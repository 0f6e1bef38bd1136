# Issue 38's arm experiment: configs/pick_place_lf_held.yaml's stages (held starts in LF as in
# HF), 6 seeds, every LF search per seed, the paper's conditions beside the HF-aware ones:
#   lf_priced        the LF search priced in predicted HF steps, "no curriculum" a possible answer;
#                    its cost model is fitted on load from the arm's cost report
#                    (configs/pick_place_fidelity_cost.yaml: 15 tasks and 6 transfer pairs drawn
#                    by the report's own seed, apart from this experiment's searches)
#   lf_raced         scratch and the search's best 3 curricula raced in HF (experiment/race.h),
#                    rungs of 100k, 200k, 400k, ... HF steps (scratch needs ~500k)
#   teacher_lf/_uniform  one HF run drawing its tasks by learning progress (rl/teacher.h), each
#                    source capped at the experiment's HF source budget (400k)
# Seeds 0-2 of scratch and handcrafted are configs/pick_place.yaml's runs (same HF stage, same
# seeds): copy them from results/pick_place/runs/ into the output folder before the first start,
# and they are read back, not retrained (docs/results.md shows a rerun equals them). So is a
# random run of those seeds, but only where the seed's own search chose 2 sources, as
# pick_place.yaml's did (random draws as many as the search chose): seeds 0 and 2, not 1.
#   lfgen experiment configs/pick_place_hf_aware.yaml --out runs/pick_place_hf_aware --jobs 2
spec: ../src/domains/pick_place/pick_place.yaml
seeds: 6
conditions: [scratch, lf_curriculum, lf_priced, lf_raced, teacher_lf, teacher_uniform, random,
             handcrafted]
handcrafted: ../src/domains/pick_place/handcrafted.json
lf_optimization: per_seed
cost_model: ../docs/fidelity/pick_place_cost/fidelity.json
race: {candidates: 3, rung_steps: 100000, eta: 2}
teacher: {sources: 3, window: 40, epsilon: 0.2}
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
