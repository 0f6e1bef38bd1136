# The LF agent for the pick-and-place grid (pick_place_grid, Discrete(7)): DQN + HER
# (`--algo her`; the variant resolves to dqn on Discrete actions: rl/her.h, rl/dqn.cc), the
# same replay, 'future' relabelling (k = 4) and normaliser as the HF agent. Changed from the
# her defaults (3 x 256, batch 256, 0.4 gradient steps per env step, epsilon 0.3):
#   hidden 2 x 128, batch 256, an update round every 10 batch steps (20 transitions) of 10
#   gradient steps: 0.5 gradient steps per env step (0.2 did not learn even the one-cell-high
#   task in 100k steps; 1.0 at 2 x 64, batch 128 learnt slower than this);
#   random_eps 0.5 (epsilon-greedy; the greedy policy is what eval.csv and the evaluated stop
#   criterion read);
#   rewards as the env gives them (-1 / +1000; her.reward_scale 0.001 did not help in a short
#   check on LF reach at 0.2 gradient steps per env step).
# Measured (lfgen train --spec src/domains/pick_place/pick_place.yaml --fidelity lf --algo her
# --config THIS --eval-every 10000 --eval-episodes 40 --seed S, plus `stop: {threshold: 1.0}` so
# that every run trains its whole budget; greedy success of 40 evaluation episodes; 2 cores
# shared with other jobs, load ~5; docs/results.md, "DQN + HER on the LF grid", has every curve):
#   the LF target from scratch (--steps 200000): seed 1 0.00 at 200k (0.03 at 90k), seed 2 0.00
#   to 100k, 0.23 at 170k, 0.40 at 190k, 0.35 at 200k: the aim (>= 0.9 within 200k from
#   scratch) is not met;
#   along src/domains/pick_place/handcrafted.json (--curriculum, --steps 100000 per task: the
#   one-cell-high 4 x 4 floor task, then the target): >= 0.9 after 30k target steps (seeds 1 and
#   2: 0.97 and 0.90 at 30k; 1.00 at 60k and 90k);
#   0.75-0.9k LF steps per second (one core, loaded machine).
her:
  hidden: [128, 128]
  batch_size: 256
  update_every: 10
  gradient_steps: 10
  target_update_every: 4
  random_eps: 0.5
# The threshold on evaluations (rl/config.h, StopCriterion::source): epsilon 0.5 spoils the
# training episodes, so the LF search reads the greedy policy every 10k steps on 40 episodes.
stop: {source: evaluation, eval_every: 10000, eval_episodes: 40, threshold: 0.85}
