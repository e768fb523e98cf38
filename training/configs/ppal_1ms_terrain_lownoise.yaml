# PPAL on the paper's terrain mix at 1 ms (issue 8), from the shipped MorAL+ terrain (moral_plus_1ms_terrain_r20's
# 89) with the actor widened by the 108 noisy-scan inputs at zero weight (runner.init_widen_actor: it starts as
# exactly that controller) and r20's curricula continued (runner.init_curricula), with the scan noise lowered to
# U(0, 0.02) m per episode (env.heightmap_noise; the paper's U(0.02, 0.1)): ours, a first stage.
# Why: the 5 ms PPAL (ppal_terrain, 522 iterations at the paper's noise) never read its scan: its scan weights
# moved as Adam moves weights under a gradient of pure noise, and a zeroed scan did as well on the stair grid
# (docs/training.md, "On terrain"). The steps it fails on are 4 cm and up, as large as the paper's noise, so
# here the scan shows them to a few mm first (a later stage would widen the noise back to the paper's); the
# evaluations keep the paper's noise. Outcome at 133: the scan is still not read (its README). Everything else is r20's: std 0.1, 80 % of the ranges, 10 % turns in
# place, 256 envs x 64 steps, worlds redrawn every 20 s, terrain SR held at 0.3 or above, skip_slow_commands.
name: ppal_1ms_terrain_lownoise
env:
  variant: ppal
  simulation:
    time_step: 0.001
  terrain_kinds: [flat, slope, stairs, hilly]
  heightmap_noise: [0.0, 0.02]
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
  init_checkpoint: checkpoints/in_progress/moral_plus_1ms_terrain_r20/checkpoints/model_000089.pt
  init_widen_actor: true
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
