# moral_plus on a terrain mix with a larger flat share at 1 ms (issue 8): moral_plus_1ms_terrain_near with
# one change, the terrain lottery flat 40 % / slope, stairs, hilly 20 % each (env.terrain_weights) instead
# of the paper's 10 / 30 / 30 / 30. Why: the terrain-trained MorAL+ (checkpoints/moral_plus_terrain/, r20's
# 89) tracks worse on flat ground than the flat one (v_x RMSE at 80 % 0.195 / 0.197 against 0.136 /
# 0.169, its rollouts at 0.54-0.67 of the commanded planar speed against the flat one's 0.87-0.90), and
# flat ground is a tenth of what it trains on. From the same start as _near (r20's 89, its curricula
# continued, the nearest-to-band rule), so the two differ in the lottery alone (docs/training.md,
# "On terrain").
name: moral_plus_1ms_terrain_near_flat40
env:
  variant: moral_plus
  simulation:
    time_step: 0.001
  terrain_kinds: [flat, slope, stairs, hilly]
  terrain_weights: {flat: 0.4, slope: 0.2, stairs: 0.2, hilly: 0.2}
  commands:
    range_fraction: 0.8
    turn_fraction: 0.1
terrain_curriculum:
  particle_filter:
    skip_slow_commands: true
    nearest_when_none_in_band: true
  sampling_range:
    initial: 0.3
    minimum: 0.3
runner:
  num_envs: 256
  steps_per_env: 64
  workers: 2
  action_std: 0.1
  init_checkpoint: checkpoints/in_progress/moral_plus_1ms_terrain_r20/checkpoints/model_000089.pt
  init_curricula: true
  checkpoint_every: 5
  keep_checkpoints: 3
  iterations: 3000
  mean_probe_every: 40
rewards:
  only_positive_rewards: false
ppo:
  num_mini_batches: 4
  learning_rate: 1.0e-4
penalty_curriculum:
  initial_penalty_scale: 0.25
  exponent: 1.0
