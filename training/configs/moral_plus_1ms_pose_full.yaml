# MorAL+ pose at the full command ranges (issue 8; ours): moral_plus_1ms_pose_wide from its iteration 180 (the
# shipped checkpoints/moral_plus_pose/) with one change, env.commands.range_fraction 1.0 instead of 0.8, and
# its robot curricula continued (runner.init_curricula), so the stand poses it reached stay in the draw.
# Why: over the full ranges ANYmal C falls in 20 of 100 segments under it (the default MorAL+: 11) and the
# unseen Laikago in 72; every stage of the pose line trained at 80 % of the ranges.
name: moral_plus_1ms_pose_full
env:
  variant: moral_plus
  simulation:
    time_step: 0.001
  terrain_kinds: [flat]
  commands:
    range_fraction: 1.0
    turn_fraction: 0.1
robot_curriculum:
  sampling:
    nominal_hfe: 0.5
    nominal_kfe: 0.2
runner:
  num_envs: 512
  steps_per_env: 32
  workers: 2
  action_std: 0.1
  init_checkpoint: checkpoints/in_progress/moral_plus_1ms_pose_wide/checkpoints/model_000180.pt
  init_curricula: true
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
