# lfgen fidelity --spec src/domains/crafter/crafter.yaml --config configs/crafter_fidelity_calibrate.yaml \
#   --out runs/fidelity_crafter_calibrate --jobs 2 --calibrate wall.width+wall.height=0.2,0.25,0.3
# Which X (metres per LF cell of the arena) makes the LF grid agree best with the TurtleBot arena?
# The 30 tasks of configs/crafter_fidelity.yaml from scratch (the same draw, seeds and budgets,
# so the same runs), without transfer pairs: the candidates are ranked by difficulty agreement.
# Measured on this machine: docs/fidelity.md.
tasks: 30
seed: 0
transfer: 0
lf: {algo: ppo, steps: 400000}
hf: {algo: ppo, steps: 1000000}
