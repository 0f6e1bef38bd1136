# The HF agent of configs/pick_place.yaml: DDPG + HER (rl/her.h) with the paper's settings
# (DOMAINS.md: actor and critic 3 x 256, Adam 1e-3, gamma 0.98, tau 0.05, batch 256, 'future'
# k = 4, exploration 0.3 random actions and 0.2 noise, replay cleared between curriculum tasks,
# networks and normaliser carried over), stopping on evaluations of the greedy policy (every
# 10k steps on 20 episodes, above 0.85): the exploring episodes' success stays below 0.3 after
# the greedy policy has learnt (README, "Off-policy agent"), so an episode criterion never holds.
# Provisional (issue 20, item 5): 3 x 256 is the width that learnt the target along the push-
# first curriculum (README); 3 x 64 did not learn the push task to 0.85 in 300k HF steps on the
# env with table targets (greedy 0.25-0.45; seed 1). The width that fits the experiment's budget
# is to be chosen from learning curves at two widths.
stop: {source: evaluation, eval_every: 10000, eval_episodes: 20, threshold: 0.85}
checkpoint_every: 50000
