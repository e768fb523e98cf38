# MorAL_blind, the gait redone (issue 8): stage 4 again from the same start (stage 3's iteration 65,
# whose policy mean stands still), with what should keep the taps from being learned at all. Every
# later MorAL_blind stage inherited stage 4's gait, which is a vibration: the actor's mean drives every
# joint target at 16-20 Hz (99 % of the action's power above 8 Hz, 0.4-0.7 rms in action units; MorAL's
# bound: 3 Hz), and the feet tap at that rate, 20-30 ms and 1 cm high (docs/training.md, "What we
# learned").
# - rewards.action_smoothness, action_smoothness_2 and joint_acceleration at four times the paper's
#   weights: times k_c 0.25 that is the paper's own weight for the three terms that price a vibration,
#   while every other penalty stays at a quarter. On stage 13's vibrating gait they cost 0.0065 per step
#   after k_c, more than walking gains over standing (0.004 of lin_vel at 40 % of the ranges); a 3 Hz
#   gait's cost a tenth of that;
# - rewards.swing_height 48: a touchdown under a moving command earns min(apex / h_t, 1), h_t = 7.5 cm
#   on A1, times k_c 12 per full-height touchdown against an air-time cost of at most 1.5;
# - rewards.air_time_min_swing 0: every loss of contact is a swing and pays the air-time cost.
# - runner.action_noise_correlation 0.9: AR(1) action noise (95 ms correlation time) instead of white.
#   With white noise at 100 Hz the action-smoothness terms mostly price the noise: at iteration 1, before any
#   vibration, they already cost 0.0054 per step of the 0.0072 they reached once the mean vibrated, so
#   their gradient against the mean's vibration is small. Correlated noise changes 3 times less from
#   one update to the next (sqrt(2 (1 - rho)) = 0.45 of its std, white: 1.41), so they see the policy.
# What did not do it, each from the same start: swing_height 24 and 48 with white noise (65 and 73
# iterations), 48 with the AR(1) noise alone (89 iterations), and 48 with the smoothness terms at four
# times the paper's weights and white noise (62 iterations): the mean vibrated at 16-17 Hz by
# iteration 5-85 every time.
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
  action_smoothness: -0.48
  action_smoothness_2: -0.2
  joint_acceleration: -4.0e-7
ppo:
  num_mini_batches: 4
  learning_rate: 1.0e-4
penalty_curriculum:
  initial_penalty_scale: 0.25
  exponent: 1.0
