# MorAL+ on the paper's terrain mix at 1 ms (issue 8): moral_plus_1ms_terrain_sr03 from its iteration 45 with
# the terrain filters' Tr_lin leaving out the time under linear commands no faster than nu_lin's
# 0.375 m/s threshold (terrain_curriculum.particle_filter.skip_slow_commands, ours). Why: there nu_lin is
# 1 only for a robot that outruns its command, so at 80 % of the ranges a perfect tracker scores at most
# 0.77; the training controllers score 0.5-0.75 on flat ground, so the filters' band [0.45, 0.95] read
# the command mix more than the world, kept ANYmal C on the easiest stairs (0.5 cm steps) and the SR
# rule's Tr_high 0.7 was out of reach. The terrain SR stays held at 0.3 or above; its critic ablation is moral_blind_1ms_terrain_skip (the same
# settings from moral_blind_1ms_terrain_sr03's 45, which carries MorAL_blind's own critic).
name: moral_plus_1ms_terrain_skip
env:
  variant: moral_plus
  simulation:
    time_step: 0.001
  terrain_kinds: [flat, slope, stairs, hilly]
  rebuild_period_s: 40.0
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
  init_checkpoint: checkpoints/in_progress/moral_plus_1ms_terrain_sr03/checkpoints/model_000045.pt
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
