# MorAL+ from the shipped MorAL, stage 1's iteration 485 at action std 0.4 (issue 8). Stage 1
# (moral_plus_from_moral.yaml, std 0.1) taught the bigger robots to stand, not to walk; stage 2
# (moral_plus_from_moral_2.yaml, std 0.2, 102 iterations) left ANYmal B and C standing too (0.03-0.07
# of the commanded planar speed in its rollouts, 0.01 under the mean) while the falls went on
# dropping (7.5 -> 1.0 per simulated minute): noise of 0.12 rad in the joint targets (std 0.2 times
# the action scale 0.6) does not start a step on the heavy robots. This run explores at std 0.4
# (0.24 rad), the std of MorAL+ stages 5-7, in which the four robots first walked. Everything else
# as stage 1. Judge it per robot by `foot_heights.joint_targets` and `swings` on
# docs/schedules/forward_walk.yaml: stride (2-4 Hz) or vibration (13-21 Hz)?
# Result (335 iterations, 5.49 M samples, 1.05 h, committed resumable at 269 in
# checkpoints/in_progress/moral_plus_from_moral_std04/): after 140-180 iterations ANYmal B and C begin
# to walk (probe mean 0.69 and 0.28 of the commanded speed at 260), not yet from a standstill on the
# nominal robots; by 335 the vibration is back (A1 70-90 % of its targets' power above 8 Hz, ANYmal B
# and C trembling at 10-13 Hz).
name: moral_plus_from_moral_std04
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
penalty_curriculum:
  initial_penalty_scale: 0.25
  exponent: 1.0
