# MorAL+ from MorAL, a new stage from moral_plus_from_moral_std04's iteration 269 (issue 8), with a
# temporal smoothness loss on the policy mean (ppo.action_smoothness_coef; ours, not the paper's:
# CAPS' temporal term, Mysore et al. 2021, squared; training/ppo.py). Everything else as std04
# (action std 0.4, k_c 0.25, unclipped reward, 80 % of the ranges).
# Why: at std 0.4 the heavy robots begin to walk after 140-180 iterations, and by 335 the gait they
# find is the vibration (joint targets at 10-21 Hz, 0.2-0.5 rad between consecutive updates), which
# takes A1's 2.5 Hz stride with it. The reward's smoothness terms could not stop that at any weight we
# tried (moral_blind_stride.yaml): they price the executed actions, so under white noise mostly the
# noise. This loss prices the mean's own change between consecutive states of an episode, by its exact
# gradient, and leaves the noise that starts the heavy robots' steps alone. Squared, so it weighs a
# vibration (0.3-0.8 action units per update) 10-50 times a 2.5-3 Hz stride (about 0.1-0.2).
# Judge it per robot by `foot_heights.joint_targets` and `swings` on docs/schedules/forward_walk.yaml.
# Result (30 iterations, 0.49 M samples): the vibration went and walking with it: probe mean 0.02 of
# the commanded speed at 20 (A1 0.05), A1 shuffles at 0.23 m/s on forward_walk.yaml, the heavy robots
# stand (checkpoints/in_progress/moral_plus_from_moral_smooth/, try c2_269).
name: moral_plus_from_moral_smooth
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
  init_checkpoint: checkpoints/in_progress/moral_plus_from_moral_std04/checkpoints/model_000269.pt
  checkpoint_every: 5
  keep_checkpoints: 3
  iterations: 3000
  mean_probe_every: 20
rewards:
  only_positive_rewards: false
ppo:
  num_mini_batches: 4
  learning_rate: 1.0e-4
  action_smoothness_coef: 2.0
penalty_curriculum:
  initial_penalty_scale: 0.25
  exponent: 1.0
