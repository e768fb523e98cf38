# MorAL_blind, the gait redone (issue 8): stage 4 again from the same start (stage 3's iteration 65,
# whose policy mean still stands), with what should stop the taps from being learned at all. Every
# later MorAL_blind stage inherited stage 4's gait: each foot leaves the ground 11-20 times a second
# for 20-30 ms, about 1 cm high (docs/training.md, "What we learned"), and five stages of reward
# changes on that lineage (stages 9-13) moved its swing height only slowly.
# - rewards.air_time_min_swing 0: every loss of contact is a swing, so each tap pays the air-time
#   touchdown cost (T - 0.5) instead of hiding under the 25 ms flicker filter;
# - rewards.swing_height 48: a touchdown under a moving command earns min(apex / h_t, 1), h_t = 7.5 cm
#   on A1. Times k_c 0.25 that is 12 per full-height touchdown against an air-time cost of at most 1.5:
#   at four touchdowns per foot per second a full-height gait earns about half of lin_vel's most (0.03
#   per step); a 1 cm tap nets 1.6 - 0.7 = 0.9 per touchdown, so tapping 15 times a second earns under
#   a third of striding at 4 (15 x 0.9 against 4 x 11.7 per foot and second);
# - runner.action_noise_correlation 0.9: the action noise an AR(1) process with a 95 ms correlation
#   time instead of white, so that exploration tries lifting a leg for a swing's length, not for one
#   10 ms control period (systems/policy.py:correlated_noise).
# The reward changes alone, with white noise, did not do it: from the same start at swing_height 24
# (65 iterations) and 48 (75 iterations) A1's policy mean tapped 13-16 times a second for 30-40 ms
# by iteration 60-70, as stage 4's did, only higher (median apex 1.4-2.6 cm at 48).
# Everything else as stage 4 (40 % of the ranges, action std 0.15, k_c held at 0.25, unclipped reward),
# so that the gait that emerges can be compared with stage 4's at the same iterations.
name: moral_blind_stride
env:
  variant: moral_blind
  terrain_kinds: [flat]
  commands:
    range_fraction: 0.4
runner:
  num_envs: 512
  steps_per_env: 32
  workers: 2
  action_std: 0.15
  init_checkpoint: checkpoints/in_progress/moral_blind_flat_3/checkpoints/model_000065.pt
  checkpoint_every: 5
  keep_checkpoints: 3
  iterations: 3000
  mean_probe_every: 20
  action_noise_correlation: 0.9
rewards:
  only_positive_rewards: false
  air_time_min_swing: 0.0
  swing_height: 48.0
ppo:
  num_mini_batches: 4
  learning_rate: 1.0e-4
penalty_curriculum:
  initial_penalty_scale: 0.25
  exponent: 1.0
