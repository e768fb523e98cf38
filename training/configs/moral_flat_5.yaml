# MorAL, stage 5 (issue 8): from stage 4's iteration 122, 80 % of the command ranges (stage 4: 60 %),
# everything else as stages 3-4 (A1 only, std 0.15, 512 envs x 32 steps, k_c 0.25, lr 1e-4); the mean
# probed every 10 iterations, the best probe kept.
# Why: at 60 % the mean sat at 0.65-0.79 of the commanded planar speed (yaw 0.67-0.75; probe score
# 0.66-0.75) from its first probe on, through iteration 120, and the rollouts at 0.76-0.78. The
# evaluations command up to 80 % of the ranges (SR* at 80 % is the issue's target).
name: moral_flat_5
env:
  variant: moral
  robots: [a1]
  terrain_kinds: [flat]
  commands:
    range_fraction: 0.8
runner:
  num_envs: 512
  steps_per_env: 32
  workers: 2
  action_std: 0.15
  init_checkpoint: checkpoints/in_progress/moral_flat_4/checkpoints/model_000122.pt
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
  initial_penalty_scale: 0.25
  exponent: 1.0
