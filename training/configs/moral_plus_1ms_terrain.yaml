# MorAL+ on the paper's terrain mix at a 1 ms physics step (issue 8): from the shipped MorAL+
# (moral_plus_1ms_std01's iteration 161), the four terrain families at the paper's lottery (flat 10 %,
# slope / stairs / hilly 30 % each) under the adaptive terrain curriculum (every configuration starts
# at SR 0.1: low slopes, few low steps). Why from this controller: it is the first four-robot gait
# here that strides (joint targets at 4-6 Hz, ANYmal B and C swinging their feet 1-7 cm high) where
# the 5 ms gaits that the earlier terrain stages started from tapped 1-2 cm and caught every 4 cm
# edge. Everything the flat stage had stays (std 0.1, 80 % of the ranges, 10 % turns in place, k_c
# 0.25); the terrain settings are moral_plus_terrain_2's (256 envs x 64 steps: half the worlds per
# worker for the memory, worlds redrawn every 40 s, probes every 40 iterations).
name: moral_plus_1ms_terrain
env:
  variant: moral_plus
  simulation:
    time_step: 0.001
  terrain_kinds: [flat, slope, stairs, hilly]
  rebuild_period_s: 40.0
  commands:
    range_fraction: 0.8
    turn_fraction: 0.1
runner:
  num_envs: 256
  steps_per_env: 64
  workers: 2
  action_std: 0.1
  init_checkpoint: checkpoints/in_progress/moral_plus_1ms_std01/checkpoints/model_000161.pt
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
