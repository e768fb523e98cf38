# moral_blind on the paper's terrain mix at 1 ms (issue 8): moral_blind_1ms_terrain_r20 from its iteration 89,
# its curricula continued (runner.init_curricula) instead of fresh draws, and one curriculum rule of ours:
# a terrain filter whose scored configurations all miss the band [0.45, 0.95] resamples toward the ones
# nearest it (particle_filter.nearest_when_none_in_band). Why: at 89 every one of A1's and Aliengo's 12
# stair configurations scored Tr_lin 0.00-0.16 (A1 on 2.6-13 cm steps, Aliengo on 4.6-7.8 cm), and
# with every weight zero the paper's rule keeps every particle, so 30 % of their episodes went to stairs
# they never learned to climb, update after update (docs/training.md, "On terrain").
# Everything else as the r20 stage: worlds redrawn every 20 s, skip_slow_commands on the terrain
# filters, terrain SR held at 0.3 or above, std 0.1, 80 % of the ranges; the critic ablation beside it
# is moral_plus_1ms_terrain_near.
name: moral_blind_1ms_terrain_near
env:
  variant: moral_blind
  simulation:
    time_step: 0.001
  terrain_kinds: [flat, slope, stairs, hilly]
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
  init_checkpoint: checkpoints/in_progress/moral_blind_1ms_terrain_r20/checkpoints/model_000089.pt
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
