# A seconds-long copy of configs/crafter_fidelity.yaml (3 tasks, 8k steps a run): every path of
# `lfgen fidelity`, nothing learnt. The documentation's tests run it.
tasks: 3
seed: 1
lf: {steps: 8192}
hf: {steps: 8192}
