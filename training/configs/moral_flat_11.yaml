# MorAL, stage 11 (issue 8): from stage 10's iteration 159 (the shipped checkpoints/moral/), the full
# command ranges (range_fraction 1.0; stages 5-10: 0.8); everything else as stage 10 (posture
# termination at 0.55 of the nominal height, std 0.05, k_c 0.54, A1 only).
# Why: at 80 % of the ranges the shipped iteration passes 94 of 100 evaluation segments, over the full
# ranges (to 1 m/s forward) 59, 32 of its 39 falls the base dropping below half its height.
name: moral_flat_11
env:
  variant: moral
  robots: [a1]
  terrain_kinds: [flat]
  terminate_on_posture: true
  posture_min_height: 0.55
  commands:
    range_fraction: 1.0
runner:
  num_envs: 512
  steps_per_env: 32
  workers: 2
  action_std: 0.05
  init_checkpoint: checkpoints/in_progress/moral_flat_10/checkpoints/model_000159.pt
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
  initial_penalty_scale: 0.54
  exponent: 1.0
