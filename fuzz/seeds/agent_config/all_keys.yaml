threads: 1
checkpoint_every: 100000
ppo:
  num_envs: 16
  rollout_steps: 64
  epochs: 2
  minibatches: 4
  learning_rate: 0.0003
  linear_lr_decay: true
  adam_epsilon: 1.0e-5
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  value_clip: 0.0
  value_coef: 0.5
  entropy_coef: 0.01
  max_grad_norm: 0.5
  normalize_advantages: true
  reward_scale: 1.0
  normalize_rewards: true
  reward_clip: 10.0
  hidden: [64, 64]
  activation: relu
  shared_network: false
  init_log_std: 0.0
reinforce:
  num_envs: 8
  batch_episodes: 10
  hidden: [10]
  activation: tanh
  learning_rate: 0.001
  rmsprop_alpha: 0.99
  rmsprop_epsilon: 1.0e-5
  epsilon: 0.1
  gamma: 0.95
  normalize_returns: true
her:
  variant: td3
  num_envs: 2
  buffer_size: 100000
  batch_size: 256
  update_every: 50
  gradient_steps: 40
  target_update_every: 40
  actor_lr: 0.001
  critic_lr: 0.001
  gamma: 0.98
  tau: 0.05
  hidden: [256, 256, 256]
  replay_k: 4
  noise_eps: 0.2
  random_eps: 0.3
  action_l2: 1.0
  obs_clip: 200.0
  norm_clip: 5.0
  norm_eps: 0.01
  clip_target: true
  keep_replay: false
  policy_delay: 2
  target_noise: 0.2
  target_noise_clip: 0.5
  init_alpha: 0.1
  alpha_lr: 0.001
  target_entropy: -1.0
stop:
  min_episodes: 30
  windows: [10, 40]
  threshold: 0.85
  min_mean_return: ~
