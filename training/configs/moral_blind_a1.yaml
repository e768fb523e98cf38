# MorAL_blind on A1 alone (issue 8): is the vibration the price of one policy for four robots?
# Every controller we trained on the four training references walks by vibrating its joint targets at
# 13-21 Hz (docs/training.md, "What we learned"); MorAL, the one trained on A1 alone, bounds at 3 Hz.
# This is stage 4 again (from stage 3's iteration 65, whose mean stands still; action std 0.15, 40 % of
# the ranges, k_c held at 0.25, the paper's reward unclipped) with env.robots [a1] as MorAL's runs had,
# and nothing else changed: if its mean learns to stride where stage 4's learnt to vibrate, sharing the
# policy across morphologies is what selects the vibration.
name: moral_blind_a1
env:
  variant: moral_blind
  robots: [a1]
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
  mean_probe_every: 20
rewards:
  only_positive_rewards: false
ppo:
  num_mini_batches: 4
  learning_rate: 1.0e-4
penalty_curriculum:
  initial_penalty_scale: 0.25
  exponent: 1.0
