# Stage 6 of the MorAL+ flat-ground controller (issue 8): stage 5's networks (iteration 371) on a command
# curriculum's first rung, 40 % of the paper's command ranges (|v_x| <= 0.4, |v_y| <= 0.3,
# |omega_z| <= 0.6), with k_c held at 0.25.
# Why: the tracking kernels saturate. For lin_vel, 1 - tanh(4 e^2) has slope 8 e (1 - tanh^2(4 e^2)) in
# the speed error e: 2.3 per m/s at e = 0.33, 1.0 at e = 0.6 and 0.01 at e = 1. Over the full ranges a
# standing robot's error is mostly above 0.5 m/s, where the first tenth of a m/s of walking earns
# almost nothing; at 40 % it earns the steepest part of the kernel (legged_gym grows its command ranges
# the same way). k_c stays at 0.25, where a step alive nets about +0.006 (stage 5's lesson).
name: moral_plus_flat_6
env:
  variant: moral_plus
  terrain_kinds: [flat]
  commands:
    range_fraction: 0.4
runner:
  num_envs: 96
  steps_per_env: 64
  workers: 2
  action_std: 0.4
  init_checkpoint: checkpoints/in_progress/moral_plus_flat_5/checkpoints/model_000371.pt
  checkpoint_every: 10
  keep_checkpoints: 3
  iterations: 3000
rewards:
  only_positive_rewards: false
ppo:
  num_mini_batches: 4
  estimator_training: joint  # as it ran (before the 'separate' default, training/ppo.py)
  learning_rate: 1.0e-4
penalty_curriculum:
  initial_penalty_scale: 0.25
  exponent: 1.0
