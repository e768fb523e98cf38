# MorAL+ on the paper's terrain mix, stage 2 (issue 8): from stage 1's iteration 60
# (moral_plus_terrain.yaml), with half the environments for twice the steps (256 x 64, the same
# 16 384 samples per iteration) and worlds redrawn every 40 s instead of 20 s. Why: on terrain a
# rollout worker held about 8 GB for its 256 worlds, and stage 1's first redraw (iteration 63) ran
# the 24 GB VM out of memory (a worker killed by the kernel, replaced: about 8 minutes lost); 128
# worlds per worker halve the memory and each redraw's time, and a 40 s redraw period halves how
# often it happens (the terrain curriculum still updates every 20 s; its draws take effect at the
# next redraw). Policy-mean probes every 40 iterations: on terrain one costs 70-100 s.
name: moral_plus_terrain_2
env:
  variant: moral_plus
  terrain_kinds: [flat, slope, stairs, hilly]
  rebuild_period_s: 40.0
  commands:
    range_fraction: 1.0
runner:
  num_envs: 256
  steps_per_env: 64
  workers: 2
  action_std: 0.15
  init_checkpoint: checkpoints/in_progress/moral_plus_terrain/checkpoints/model_000060.pt
  checkpoint_every: 5
  keep_checkpoints: 3
  iterations: 3000
  mean_probe_every: 40
rewards:
  only_positive_rewards: false
ppo:
  num_mini_batches: 4
  learning_rate: 1.0e-4
  estimator_training: separate
  estimator_learning_rate: 1.0e-3
penalty_curriculum:
  initial_penalty_scale: 0.25
  exponent: 1.0
