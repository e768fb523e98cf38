# moral_plus on the paper's terrain mix at 1 ms (issue 8): moral_plus_1ms_terrain_skip from its iteration 82
# with each worker's worlds redrawn every 20 s of rollout (env.rebuild_period_s, the default and the paper's
# N_traj) instead of 40 s. Why: at 40 s a slot kept its terrain for about 62 iterations on this machine,
# and the terrain curriculum updates every 20 s, so every other update's particles were never built
# before the next one replaced them; in the skip stage's first 75 iterations the curricula updated twice and
# the worlds were redrawn once. A redraw adds about 60 s to a shared iteration (45 s without one), about
# 4 % at 20 s.
# Everything else as the skip stage (skip_slow_commands on the terrain filters, terrain SR held at 0.3
# or above); the critic ablation beside it is moral_blind_1ms_terrain_r20.
name: moral_plus_1ms_terrain_r20
env:
  variant: moral_plus
  simulation:
    time_step: 0.001
  terrain_kinds: [flat, slope, stairs, hilly]
  commands:
    range_fraction: 0.8
    turn_fraction: 0.1
terrain_curriculum:
  particle_filter:
    skip_slow_commands: true
  sampling_range:
    initial: 0.3
    minimum: 0.3
runner:
  num_envs: 256
  steps_per_env: 64
  workers: 2
  action_std: 0.1
  init_checkpoint: checkpoints/in_progress/moral_plus_1ms_terrain_skip/checkpoints/model_000082.pt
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
