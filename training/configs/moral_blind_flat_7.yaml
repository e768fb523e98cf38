# MorAL_blind, stage 7 (issue 8): from stage 6's iteration 355, 80 % of the command ranges as stage 6,
# the action std lowered 0.15 -> 0.1, everything else as stages 4-6 (512 envs x 32 steps, k_c 0.25).
# Why: stage 6's noisy rollouts plateaued at 0.72-0.73 of the commanded planar speed from iteration
# 150 on while its policy mean reached 0.65-0.81 (the probes): the mean now carries the gait, so the
# exploration noise mostly costs tracking (MorAL+'s lesson, docs/training.md), and the evaluation's
# v_x RMSE (0.160 / 0.202 m/s on A1 / ANYmal C at iteration 200, target 0.10) is the target not met.
name: moral_blind_flat_7
env:
  variant: moral_blind
  terrain_kinds: [flat]
  commands:
    range_fraction: 0.8
runner:
  num_envs: 512
  steps_per_env: 32
  workers: 2
  action_std: 0.1
  init_checkpoint: checkpoints/in_progress/moral_blind_flat_6/checkpoints/model_000355.pt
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
