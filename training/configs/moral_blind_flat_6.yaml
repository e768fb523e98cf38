# MorAL_blind, stage 6 (issue 8): from stage 5's last checkpoint (iteration 200), 80 % of the command
# ranges (stage 5: 60 %), everything else as stages 4-5 (std 0.15, 512 envs x 32 steps, k_c held at 0.25).
# Why: in stage 5 the policy mean (the probes, 48 environments of the 60 % distribution) went 0.42 ->
# 0.55-0.59 of the commanded planar speed in 140 iterations and then sat there (0.51 at 160 and 180),
# Aliengo's mean starting to step (0.02 -> 0.1-0.3). The evaluations command up to 80 % of the ranges
# (SR* at 80 % is the issue's target); MorAL+ went 60 -> 80 % at the same point.
name: moral_blind_flat_6
env:
  variant: moral_blind
  terrain_kinds: [flat]
  commands:
    range_fraction: 0.8
runner:
  num_envs: 512
  steps_per_env: 32
  workers: 2
  action_std: 0.15
  init_checkpoint: checkpoints/in_progress/moral_blind_flat_5/checkpoints/model_000200.pt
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
