# MorAL+ from MorAL with the smoothness loss on the policy mean (ppo.action_smoothness_coef 0.5; ours),
# from the start std04 had: moral_plus_from_moral's iteration 485, where A1 strides at 2.5 Hz and the
# heavy robots stand. Everything else as std04 (action std 0.4, k_c 0.25, unclipped reward, 80 % of the
# ranges). Why: std04 found its heavy robots' gait at 140-180 iterations and it was the vibration; here
# the loss is there before any vibration, to keep it from being the cheapest gait to find, rather than
# to cure one (moral_plus_from_moral_smooth.yaml: from std04's 269 at coef 2 the mean stopped walking on
# every robot within 20 iterations). At 0.5 a vibration of 0.5 action units per update costs about
# 0.13 of loss, A1's stride about 0.01.
# Result (122 iterations, 2.00 M samples): A1 kept a 2.5-2.7 Hz stride on forward_walk.yaml but its
# swings flattened (front apex 5.8 -> 1.1-4.4 cm), the probe's mean stood on every robot from 40 on,
# no heavy robot started a gait (checkpoints/in_progress/moral_plus_from_moral_smooth/, try c05_485).
# Stopped for the 1 ms physics step (moral_plus_from_moral_1ms.yaml).
name: moral_plus_from_moral_smooth_485
env:
  variant: moral_plus
  terrain_kinds: [flat]
  commands:
    range_fraction: 0.8
runner:
  num_envs: 512
  steps_per_env: 32
  workers: 2
  action_std: 0.4
  init_checkpoint: checkpoints/in_progress/moral_plus_from_moral/checkpoints/model_000485.pt
  checkpoint_every: 5
  keep_checkpoints: 3
  iterations: 3000
  mean_probe_every: 20
rewards:
  only_positive_rewards: false
ppo:
  num_mini_batches: 4
  learning_rate: 1.0e-4
  action_smoothness_coef: 0.5
penalty_curriculum:
  initial_penalty_scale: 0.25
  exponent: 1.0
