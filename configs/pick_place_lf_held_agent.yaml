# The LF agent of configs/pick_place_lf_held.yaml: configs/pick_place_lf_agent.yaml with held
# starts (her.held_start 0.5, pick_place_grid's twin of the HF agent's aid: half of the training
# episodes start with the cube held in the effector's cell; evaluations never do). Everything
# else is that file's, whose header says how it was chosen.
# Measured (lfgen train --spec src/domains/pick_place/pick_place.yaml --fidelity lf --algo her
# --config THIS --steps 200000 --eval-every 10000 --eval-episodes 40 --seed S, with `threshold:
# 1.0` so that the run trains its whole budget; 2026-12-24, two runs at once, 2.3k LF steps/s
# each): the LF target from scratch, greedy success 0.00 to 100k, then seed 1 0.65 at 160k and
# 0.85 at 200k, seed 2 0.70 at 160k and 0.90 at 190k-200k. Without held starts the same runs
# end at 0.00 and 0.35 (docs/results.md, "DQN + HER on the LF grid").
her:
  hidden: [128, 128]
  batch_size: 256
  update_every: 10
  gradient_steps: 10
  target_update_every: 4
  random_eps: 0.5
  held_start: 0.5
# The threshold on evaluations (rl/config.h, StopCriterion::source): epsilon 0.5 spoils the
# training episodes, so the LF search reads the greedy policy every 10k steps on 40 episodes.
stop: {source: evaluation, eval_every: 10000, eval_episodes: 40, threshold: 0.85}
