# MorAL, stage 6 (issue 8): from stage 5's iteration 100, the action std lowered 0.15 -> 0.1, everything
# else as stage 5 (A1 only, 80 % of the command ranges, 512 envs x 32 steps, k_c 0.25, lr 1e-4); the mean
# probed every 10 iterations, the best probe kept.
# Why: at 80 % the mean's falls went 0.10 -> 0 per environment in 40 iterations and its tracking then sat
# level (0.67-0.76 of the planar speed, yaw 0.70-0.75, probe score 0.71-0.75), the rollouts at 0.71-0.75.
# MorAL_blind's stage 7 lowered the std at the same point and its mean rose 0.75 -> 0.79-0.87.
name: moral_flat_6
env:
  variant: moral
  robots: [a1]
  terrain_kinds: [flat]
  commands:
    range_fraction: 0.8
runner:
  num_envs: 512
  steps_per_env: 32
  workers: 2
  action_std: 0.1
  init_checkpoint: checkpoints/in_progress/moral_flat_5/checkpoints/model_000100.pt
  checkpoint_every: 5
  keep_checkpoints: 3
  iterations: 3000
  mean_probe_every: 10
rewards:
  only_positive_rewards: false
ppo:
  num_mini_batches: 4
  learning_rate: 1.0e-4
penalty_curriculum:
  initial_penalty_scale: 0.25
  exponent: 1.0
