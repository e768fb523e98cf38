# MorAL_blind, stage 5 (issue 8): from stage 4's last checkpoint, 60 % of the command ranges (stage 4:
# 40 %), everything else as stage 4 (std 0.15, 512 envs x 32 steps, k_c held at 0.25).
# Why: over stage 4 the policy mean (runner.mean_probe_every: 48 environments of the training
# distribution, 4 s, no action noise) rose from 0.08 to about 0.5 of the commanded planar speed (A1 0.78,
# ANYmal B 0.91, ANYmal C 0.6 at iteration 320; Aliengo's mean stands under the small commands of the 40 %
# range). The evaluations command up to 80 % of the ranges, where the shipped stage 4 failed mostly by
# tracking (A1) and falls (ANYmal C, 59/100); 60 % is the step towards them, as MorAL+ went 40 -> 60 -> 80.
name: moral_blind_flat_5
env:
  variant: moral_blind
  terrain_kinds: [flat]
  commands:
    range_fraction: 0.6
runner:
  num_envs: 512
  steps_per_env: 32
  workers: 2
  action_std: 0.15
  init_checkpoint: checkpoints/in_progress/moral_blind_flat_4/checkpoints/model_000355.pt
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
