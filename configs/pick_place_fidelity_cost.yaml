# The HF evidence for the arm's cost model (issue 38): the tasks and transfer pairs whose HF runs
# configs/pick_place_hf_aware.yaml's lf_priced search is priced by, drawn apart from that
# experiment's searches (this report's own seed draws them).
#   lfgen fidelity --spec src/domains/pick_place/pick_place.yaml \
#     --config configs/pick_place_fidelity_cost.yaml --out runs/fidelity_pick_place_cost --jobs 2
# configs/pick_place_fidelity.yaml (8 tasks, reach and pick, 150k HF steps) cannot fit a model:
# its picks never reached the HF threshold, and the priced search needs a term for every goal of
# the task space. So here: 16 tasks, 4 of each goal (task i has goal i mod 4), in the smaller
# workspaces (max_size 0.3), and 5 transfer pairs (tasks 0, 3, 6, 9, 12: a reach, a
# pick_and_place, a pick, a push and a reach, each followed by the target), so the after-curriculum
# term is fitted from the target itself. The agents and budgets are the experiment's: the LF
# agent with held starts (configs/pick_place_lf_held_agent.yaml), LF source tasks 100k, HF
# source tasks 400k, and 700k for each drawn task and target (scratch learns the target in
# 460k-600k HF steps, results/pick_place).
# Sized from measured rates (results/pick_place/runs: ~650 HF steps/s a run, two at a time): a
# reach ~20k HF steps, a push ~150k, a pick 300k-700k, a pick_and_place 60k-700k, the target
# ~550k, a pair ~500k: ~7M HF steps, ~3 core-hours (~1.5 h with --jobs 2); LF ~20 core-minutes.
tasks: 16
seed: 0
transfer: 5
goals: [reach, push, pick, pick_and_place]
max_size: 0.3
lf: {algo: her, agent: pick_place_lf_held_agent.yaml, steps: 200000, source_steps: 100000}
hf: {algo: her, agent: pick_place_hf_agent.yaml, steps: 700000, source_steps: 400000}
