# MorAL_blind, stage 10 (issue 8): from stage 8's iteration 462, everything as stage 8 (commands
# redrawn every 2 s, 80 % of the ranges, action std 0.1, k_c 0.25) except that the air-time term
# counts every loss of foot contact as a swing (rewards.air_time_min_swing 0 instead of 0.025 s).
# Why: the shipped controllers do not stride, they tap. At a constant 0.6 m/s every shipped
# controller (A1; MorAL_blind on ANYmal C too) lifts each foot up to 15 times a second for 10-20 ms
# (median 0.01-0.02 s), about 1 cm high: just under the 0.025 s below which the air-time
# term treats a loss of contact as contact flicker, so those hops pay none of the term's
# (T_swing - 0.5 s) touchdown cost while a real swing of 0.3 s pays 0.2 s of it. The filter was
# added for a standing policy learning from scratch (docs/training.md, "Contact flicker"); a walking
# policy has found it as a loophole. With every swing counted each 20 ms tap costs 0.48 s of air
# time (6 x 0.48 x dt x k_c = 0.0072 per tap, about 0.4 per second of this gait against up to 4.5
# of tracking reward), so fewer, longer swings pay; longer swings are what lifts feet.
name: moral_blind_flat_10
env:
  variant: moral_blind
  terrain_kinds: [flat]
  commands:
    range_fraction: 0.8
    resample_period: 2.0
runner:
  num_envs: 512
  steps_per_env: 32
  workers: 2
  action_std: 0.1
  init_checkpoint: checkpoints/in_progress/moral_blind_flat_8/checkpoints/model_000462.pt
  checkpoint_every: 5
  keep_checkpoints: 3
  iterations: 3000
  mean_probe_every: 20
rewards:
  only_positive_rewards: false
  air_time_min_swing: 0.0
ppo:
  num_mini_batches: 4
  learning_rate: 1.0e-4
penalty_curriculum:
  initial_penalty_scale: 0.25
  exponent: 1.0
