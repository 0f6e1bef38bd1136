# The HF evidence for the arm's cost model (issue 38): the tasks and transfer pairs whose HF runs
# configs/pick_place_hf_aware.yaml's lf_priced search is priced by, drawn apart from that
# experiment's searches (this report's own seed draws them).
#   lfgen fidelity --spec src/domains/pick_place/pick_place.yaml \
#     --config configs/pick_place_fidelity_cost.yaml --out runs/fidelity_pick_place_cost --jobs 2
# configs/pick_place_fidelity.yaml (8 tasks, reach and pick, 150k HF steps) cannot fit a model:
# its picks never reached the HF threshold, and the priced search needs a term for every goal of
# the task space (reach, pick, pick_and_place; a push is a one-cell-high pick_and_place). So here:
# 15 tasks, 5 of each goal (task i has goal i mod 3), in the smaller workspaces (max_size 0.3),
# and 6 transfer pairs (tasks 0, 2, 5, 7, 10, 12: two of each goal, each followed by the target),
# so the after-curriculum term is fitted from the target itself. The agents and budgets are the experiment's: the LF
# agent with held starts (configs/pick_place_lf_held_agent.yaml), LF source tasks 100k, HF
# source tasks 400k, and 700k for each drawn task and target (scratch learns the target in
# 460k-600k HF steps, results/pick_place).
# Sized from measured rates (results/pick_place/runs: ~650 HF steps/s a run, two at a time): a
# reach ~20k HF steps, a pick 300k-700k, a pick_and_place 60k-700k, the target ~550k, a pair
# ~500k: ~7.7M HF steps, ~3.3 core-hours (~1.7 h with --jobs 2); LF ~20 core-minutes. Measured
# (docs/fidelity/pick_place_cost): 7.51M HF steps, 5.8 HF core-hours (timing.json), 1.47M LF steps.
tasks: 15
seed: 0
transfer: 6
goals: [reach, pick, pick_and_place]
max_size: 0.3
lf: {algo: her, agent: pick_place_lf_held_agent.yaml, steps: 200000, source_steps: 100000}
hf: {algo: her, agent: pick_place_hf_agent.yaml, steps: 700000, source_steps: 400000}
