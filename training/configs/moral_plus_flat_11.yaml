# Stage 11 of the MorAL+ flat-ground controller (issue 8): stage 10's networks (iteration 135) with the
# estimator trained apart from the policy (ppo.estimator_training: separate, Adam at a fixed 1e-3 on the
# paper's regression loss; the actor reads the estimates its rollout executed). Everything else is stage
# 10's: the full command ranges, action std 0.2, 512 environments x 32 steps, k_c held at 0.25.
# Why: in stages 1-10 the policy gradient also flowed into the estimator at the KL-limited rate (2e-5
# with std 0.2), and v* missed the true base velocity by 0.2-0.4 m/s RMS on the nominal robots, about the
# velocities' own spread; fitted by regression alone, the same network on the same rollouts reached
# 0.13 / 0.11 / 0.07 m/s (docs/training.md). The actor's velocity feedback is only as good as v*.
name: moral_plus_flat_11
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
  init_checkpoint: checkpoints/in_progress/moral_plus_flat_10/checkpoints/model_000135.pt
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
