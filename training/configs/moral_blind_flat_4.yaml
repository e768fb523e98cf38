# MorAL_blind, stage 4 (issue 8): from stage 3 (65 iterations at action std 0.25), whose rollouts
# reached 0.50 of the commanded planar speed under the noise but whose policy mean still moved only
# 0.08 (0.03 at stage 3's start; 48 environments of the training distribution, 4 s): at std 0.25 the
# noise still makes most of the steps. Std 0.15 leaves the mean to make them; everything else as stage 3.
name: moral_blind_flat_4
env:
  variant: moral_blind
  terrain_kinds: [flat]
  commands:
    range_fraction: 0.4
runner:
  num_envs: 512
  steps_per_env: 32
  workers: 2
  action_std: 0.15
  init_checkpoint: checkpoints/in_progress/moral_blind_flat_3/checkpoints/model_000065.pt
  checkpoint_every: 5
  keep_checkpoints: 3
  iterations: 3000
rewards:
  only_positive_rewards: false
ppo:
  num_mini_batches: 4
  learning_rate: 1.0e-4
penalty_curriculum:
  initial_penalty_scale: 0.25
  exponent: 1.0
