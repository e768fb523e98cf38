# Stage 4 of the MorAL+ flat-ground controller (issue 8): stage 3's networks (iteration 339) after the
# base/thigh collision filter (models/sdf.py).
# Why: stages 1-3 (5.44 M samples) stand and balance but never step (tracking/planar_speed_ratio
# 0.00-0.02). One sampled robot in six had its thigh capsule touching the base box once HAA moved, a
# self-collision that ends the episode with the termination penalty: for those robots any leg motion
# was punished, and 0.4-0.7 of ended episodes were such early terminations. With the filter, leg
# motion is no longer fatal; the action std goes from 0.25 to 0.4 (on stage 2's policy 0.4 gave no
# falls in 4 x 4 s and 20-40 % more base motion; 0.6 fell) so that stepping is explored. The penalty
# curriculum restarts at 0.5 (stage 3 ended at 0.65) and reaches 0.9 after ~580 iterations.
name: moral_plus_flat_4
env:
  variant: moral_plus
  terrain_kinds: [flat]
runner:
  num_envs: 96
  steps_per_env: 64
  workers: 2
  action_std: 0.4
  init_checkpoint: checkpoints/in_progress/moral_plus_flat_3/checkpoints/model_000339.pt
  checkpoint_every: 10
  keep_checkpoints: 3
  iterations: 3000
rewards:
  only_positive_rewards: false
ppo:
  num_mini_batches: 4
  estimator_training: joint  # as it ran (before the 'separate' default, training/ppo.py)
  learning_rate: 1.0e-4
penalty_curriculum:
  initial_penalty_scale: 0.5
  exponent: 0.997
