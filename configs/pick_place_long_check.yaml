# The agent of the long pick-and-place checks (docs/results.md, "Pick-and-place on the target
# task"): the paper's DDPG + HER (HerConfig's defaults: 3 x 256 networks, exploration 0.3 random
# actions and 0.2 noise) with a segment, and a checkpoint, every 100k steps. The segment length
# is part of what a run is (rl/train.h: each segment's envs are seeded afresh), so the checks
# name this file.
checkpoint_every: 100000
