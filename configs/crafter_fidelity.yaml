# lfgen fidelity --spec src/domains/crafter/crafter.yaml --config configs/crafter_fidelity.yaml
# Is the LF grid a good proxy for the TurtleBot arena? 30 tasks drawn from the task space
# (10 per goal, over the arena's sizes), each trained from scratch in LF and in HF with the
# default PPO agents, each run until its stop criterion holds or its budget is spent.
# Sizing, not yet run on this machine (issue 22, item 3): about 30 x (LF 1M + HF 2M) steps.
tasks: 30
seed: 0
lf: {algo: ppo, steps: 1000000}
hf: {algo: ppo, steps: 2000000}
