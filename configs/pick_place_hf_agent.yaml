# The HF agent of configs/pick_place.yaml: DDPG + HER (rl/her.h) with the paper's settings
# (DOMAINS.md: Adam 1e-3, gamma 0.98, tau 0.05, batch 256, 'future' k = 4, replay cleared between
# curriculum tasks, networks and normaliser carried over) except two, chosen so that the
# experiment fits an hour on a 2-core machine and its stop criterion can hold:
#   hidden 3 x 64 instead of 3 x 256: 3.6-4.9x the training rate here (bench/rl_her_bench.cc,
#     715-1180 vs 200-243 env steps per CPU-second; updates are ~90% of the time at 3 x 256);
#   random_eps 0.1 and noise_eps 0.1 instead of 0.3 and 0.2: the stop criterion (rl/criterion.h)
#     counts the training episodes' successes, which the HER paper's exploration keeps low
#     (reach: 0.08 with exploration against 0.96 greedy after 6000 steps, her_test.cc).
# `lfgen train --algo her` without --config uses the paper's 3 x 256, 0.3 and 0.2.
her:
  hidden: [64, 64, 64]
  random_eps: 0.1
  noise_eps: 0.1
checkpoint_every: 20000
