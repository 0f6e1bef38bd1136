# The HF agent of configs/pick_place.yaml: DDPG + HER (rl/her.h) with the paper's settings
# (DOMAINS.md: Adam 1e-3, gamma 0.98, tau 0.05, batch 256, 'future' k = 4, exploration 0.3
# random actions and 0.2 noise, replay cleared between curriculum tasks, networks and normaliser
# carried over) except the width (actor and critic 3 x 128, not the paper's 3 x 256) and held
# starts (below).
# Why 128 (issue 20, item 5; docs/results.md, "The pick-and-place experiment"): a gradient step costs
# 3.1 ms at 3 x 128 against 10.0 ms at 3 x 256 (bench/rl_gemm_bench.cc), so an HF step with its
# 0.4 gradient steps is ~1.7 ms against ~4.4 ms; 15 runs of up to 1M HF steps are ~3.5 hours of
# both cores at 128 and ~9 at 256. On the push-first curriculum the two widths learn the push
# task at the same rate per HF step (greedy success, 20 episodes, seed 1: 0.25-0.35 at 50k
# steps for both); 3 x 64 did not learn the push task to 0.85 in 300k HF steps on the earlier
# env (greedy 0.25-0.45).
# Measured since, in the experiment (docs/results.md): at 3 x 128 the push is learnt to
# threshold (330k-390k HF steps on two seeds of three) but the target after it stays at a
# pushing policy's level (greedy 0.20-0.35 after 600k+ target steps), where 3 x 256 on the
# earlier arm learnt it in 100k-150k. 3 x 256 on the current arm does the same as 3 x 128 (one
# seed), which points at the arm's changes, not the width (docs/results.md).
# Stops on evaluations of the greedy policy (every 10k steps on 20 episodes, above 0.85): the
# exploring episodes' success stays below 0.3 after the greedy policy has learnt (docs/results.md,
# "Off-policy agent"), so an episode criterion never holds.
# Held starts (issue 20, stop 33; docs/results.md, "Held starts"): half of the training episodes
# start with the cube in the gripper, the HER paper's exploration aid for pick-and-place
# (Andrychowicz et al. 2017, sec. 4.1); evaluations, and so every threshold, never start held.
# On the current arm, seed 3, greedy success on 20 target episodes: the push-first curriculum at
# 3 x 256 without them learnt the lift after 1.0M target steps (0.45 at 450k, 0.75 at 850k); with
# them from the same push-end policy, 0.85 at 200k; at 3 x 128 with them in the push and the
# target, 0.35 at the target's start and 0.95 at 100k. From scratch at 3 x 256 they showed
# nothing by 400k (greedy 0.00-0.05); the experiment's three scratch runs at 3 x 128 with them
# reached the threshold at 460k, 570k and 580k.
her: {hidden: [128, 128, 128], held_start: 0.5}
stop: {source: evaluation, eval_every: 10000, eval_episodes: 20, threshold: 0.85}
checkpoint_every: 50000
