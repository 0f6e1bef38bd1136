# lfgen fidelity --spec src/domains/crafter/crafter.yaml --config configs/crafter_fidelity.yaml \
#   --out runs/fidelity_crafter --jobs 2
# Is the LF grid a good proxy for the TurtleBot arena? 30 tasks drawn from the task space (10 per
# goal, over the arena's sizes), each trained from scratch in LF and in HF with the default PPO
# agents, and 12 of them (4 per goal, spread over the sizes) as source tasks followed by the target,
# in both fidelities. Budgets are the paper's protocol's (configs/crafter_paper.yaml): LF source
# 200k and target 400k steps, HF source 500k and target 1M; every run stops at its threshold.
# Measured on this machine: docs/fidelity.md.
tasks: 30
seed: 0
transfer: 12
lf: {algo: ppo, steps: 400000, source_steps: 200000}
hf: {algo: ppo, steps: 1000000, source_steps: 500000}
