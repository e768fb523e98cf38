# Stage 10 of the MorAL+ flat-ground controller (issue 8): stage 9's networks (iteration 310, shipped as
# checkpoints/moral_plus/) on the full command ranges (stage 9: 80 %), the SR* protocol's. Everything else
# is stage 9's: action std 0.2, 512 environments x 32 steps, k_c held at 0.25.
# Why: stage 9's networks reach SR* 1.00 (A1) and 0.92 (ANYmal C) at 80 % of the ranges but 0.95 and 0.62
# over the full ranges, where ANYmal C falls in 34 of 100 segments.
name: moral_plus_flat_10
env:
  variant: moral_plus
  terrain_kinds: [flat]
  commands:
    range_fraction: 1.0
runner:
  num_envs: 512
  steps_per_env: 32
  workers: 2
  action_std: 0.2
  init_checkpoint: checkpoints/in_progress/moral_plus_flat_9/checkpoints/model_000310.pt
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
