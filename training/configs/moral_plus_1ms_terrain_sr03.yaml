# MorAL+ on the paper's terrain mix at 1 ms, harder worlds (issue 8): moral_plus_1ms_terrain from its
# iteration 242 with every terrain pair's sampling range held at 0.3 or above (ours; the paper starts at
# SR_0 0.1 and steps 0.01 per curriculum update). Why: on these 2 cores a curriculum update comes every
# 20 s of rollout per environment, about 33 iterations, so in 242 iterations the SR rose from 0.1 to at
# most 0.12, and the particle filters kept ANYmal C on 0.5-2.5 cm steps with 12 cm treads and hills of
# z_scale 0.14-0.18. The evaluations ask more: the stair grid starts at 2 and 4 cm steps on 10-50 cm
# treads and rough ground is hills at SR 0.3 (z_scale up to 0.33), where the stage at 235 fell in 9 of
# 10 segments (the flat MorAL+ 7 of 10). At SR 0.3 fresh worlds hold stairs of up to 0.46 m in 1-7
# steps with 7-22 cm treads, slopes to 0.1 m and hills to z_scale 0.33; the filters still drop the
# worlds the controller cannot track on. Everything else is moral_plus_1ms_terrain's.
name: moral_plus_1ms_terrain_sr03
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
  sampling_range:
    initial: 0.3
    minimum: 0.3
runner:
  num_envs: 256
  steps_per_env: 64
  workers: 2
  action_std: 0.1
  init_checkpoint: checkpoints/in_progress/moral_plus_1ms_terrain/checkpoints/model_000242.pt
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
