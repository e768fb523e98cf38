# Stage 12 of the MorAL+ flat-ground controller (issue 8): PPO from the DAgger student of stage 10's
# networks (ppal distill, checkpoints/in_progress/moral_plus_distill/), with the estimator trained apart
# from the policy as in stage 11. Everything else is stage 11's: the full command ranges, action std 0.2,
# 512 environments x 32 steps, k_c held at 0.25.
# Why: stage 11 switched stage 10's networks to the separately trained estimator directly; v* became the
# velocity, the actor lost the command-like v* it had learned to walk on, and stood: the planar speed
# fraction fell from 0.70 to 0.09 in 10 iterations and had climbed back to 0.30 after 107. The student
# walks like the teacher (0.6-0.7) while reading estimates fitted to the true velocity.
name: moral_plus_flat_12
env:
  variant: moral_plus
  terrain_kinds: [flat]
  commands:
    range_fraction: 1.0
runner:
  num_envs: 512
  steps_per_env: 32
  workers: 2
  action_std: 0.2
  init_checkpoint: checkpoints/in_progress/moral_plus_distill/checkpoints/model_000006.pt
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
