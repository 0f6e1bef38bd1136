# lfgen fidelity --spec src/domains/pick_place/pick_place.yaml \
#   --config configs/pick_place_fidelity.yaml --out runs/fidelity_pick_place --jobs 2
# Is the LF grid a good proxy for the Panda arm, on the tasks whose HF runs are affordable here?
# 8 tasks, reach and pick (4 each), in the smallest workspaces (max_size 0.3: the mean of the
# workspace's length, width and height at most 30% up their LF ranges of 1..8 cells), each
# trained from scratch in LF (DQN + HER) and in HF (DDPG + HER, 3 x 128) with the experiment's
# agents (configs/pick_place.yaml), both stopping on evaluations of the greedy policy. No
# transfer pairs: their target is the experiment's, which scratch does not learn in 1M HF steps.
# HF budget 150k steps a run: ~1.7 ms an HF step here, so at most ~35 core-minutes for the 8.
# Measured on this machine: docs/fidelity.md.
tasks: 8
seed: 0
transfer: 0
goals: [reach, pick]
max_size: 0.3
lf: {algo: her, agent: pick_place_lf_agent.yaml, steps: 100000}
hf: {algo: her, agent: pick_place_hf_agent.yaml, steps: 150000}
