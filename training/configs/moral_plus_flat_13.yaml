# MorAL+, stage 13 (issue 8): from stage 12 (311 iterations, the shipped checkpoints/moral_plus), action
# std 0.2 -> 0.1. Why: stage 12's policy mean achieves 0.69 of the commanded planar speed on the full
# ranges against 0.87 for the same networks at std 0.2 (48 environments of the training distribution,
# 4 s): the noise still makes part of the motion (docs/training.md, "the action noise can walk for the
# policy"), and the evaluations and the robot run the mean. Everything else as stage 12.
name: moral_plus_flat_13
env:
  variant: moral_plus
  terrain_kinds: [flat]
  commands:
    range_fraction: 1.0
runner:
  num_envs: 512
  steps_per_env: 32
  workers: 2
  action_std: 0.1
  init_checkpoint: checkpoints/in_progress/moral_plus_flat_12/checkpoints/model_000311.pt
  checkpoint_every: 5
  keep_checkpoints: 3
  iterations: 3000
rewards:
  only_positive_rewards: false
ppo:
  num_mini_batches: 4
  learning_rate: 1.0e-4
  estimator_training: separate
  estimator_learning_rate: 1.0e-3
penalty_curriculum:
  initial_penalty_scale: 0.25
  exponent: 1.0
