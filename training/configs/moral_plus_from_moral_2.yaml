# MorAL+ from the shipped MorAL, stage 2 (issue 8): more action noise, so that the bigger robots
# find a gait. Stage 1 (moral_plus_from_moral.yaml, 485 iterations at action std 0.1) taught them to
# stand: falls per simulated minute 172 -> 3, the probe's falls per environment in 4 s 9.0 -> 0.19,
# while A1 kept MorAL's 3 Hz bound (policy mean 0.77-0.81 of the commanded planar speed). But from
# iteration ~300 its per-step reward stayed at 0.023-0.024 with ANYmal B and C at 0.02-0.11 of the
# commanded speed even under the noise, and their policy means stand still under every command: at
# std 0.1 (0.06 rad in the joint targets, action scale 0.6) the noise no longer starts a step on the
# heavy robots. The four-robot MorAL+ stages
# that walked ANYmal B and C explored at std 0.2-0.4. This stage: stage 1's iteration 485, action
# std 0.2, everything else as stage 1. Judge it per robot by `foot_heights.joint_targets` and `swings`
# on docs/schedules/forward_walk.yaml: does the new gait stride (2-4 Hz), or vibrate (13-21 Hz)?
# Result (102 iterations, 1.67 M samples, 0.31 h, stopped): neither; ANYmal B and C kept standing (0.03-0.07
# of the commanded speed in the rollouts), falls 7.5 -> 1.0 per simulated minute. Left aside for
# moral_plus_from_moral_std04.yaml (std 0.4 from the same iteration 485); record in
# checkpoints/in_progress/moral_plus_from_moral/.
name: moral_plus_from_moral_2
env:
  variant: moral_plus
  terrain_kinds: [flat]
  commands:
    range_fraction: 0.8
runner:
  num_envs: 512
  steps_per_env: 32
  workers: 2
  action_std: 0.2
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
