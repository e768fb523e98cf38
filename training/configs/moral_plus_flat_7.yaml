# Stage 7 of the MorAL+ flat-ground controller (issue 8): stage 6's networks (iteration 284) with a batch
# 2.7x larger, 512 environments x 32 steps = 16 384 samples per iteration (stage 6: 96 x 64 = 6 144;
# legged_gym: 4 096 x 24 = 98 304). Everything else is stage 6's: 40 % of the command ranges, k_c held at
# 0.25, action std 0.4.
# Why: in stage 6 (284 iterations, 1.75 M samples) the fraction of the commanded planar speed achieved
# rose from 0.03-0.04 to 0.06-0.09 and of the yaw rate from 0.05 to 0.2-0.3, then flattened, while every
# update moved the policy by the KL target (0.012 at learning rates 4e-5 to 8e-5): with 6 144 samples the
# direction of each step is mostly noise. The vectorised environments (training/vector_env.py) made
# collection 2-3x faster, so a bigger batch costs the same per sample.
name: moral_plus_flat_7
env:
  variant: moral_plus
  terrain_kinds: [flat]
  commands:
    range_fraction: 0.4
runner:
  num_envs: 512
  steps_per_env: 32
  workers: 2
  action_std: 0.4
  init_checkpoint: checkpoints/in_progress/moral_plus_flat_6/checkpoints/model_000284.pt
  checkpoint_every: 5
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
