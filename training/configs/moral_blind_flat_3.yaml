# MorAL_blind, stage 3 (issue 8): from stage 2 (415 iterations), whose robots moved 0.4 of the commanded
# planar speed in training but whose policy *mean* does not step at all (ppal simulate, A1, Aliengo,
# ANYmal C, commands inside the 40 % range: 0.00 m/s forward): at action std 0.4 the noise made the
# steps. A smaller std (0.25, as MorAL+ went 0.4 -> 0.3 -> 0.2 in its stages 8-9) makes the mean carry
# the gait; everything else as stage 2.
name: moral_blind_flat_3
env:
  variant: moral_blind
  terrain_kinds: [flat]
  commands:
    range_fraction: 0.4
runner:
  num_envs: 512
  steps_per_env: 32
  workers: 2
  action_std: 0.25
  init_checkpoint: checkpoints/in_progress/moral_blind_flat_2/checkpoints/model_000415.pt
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
