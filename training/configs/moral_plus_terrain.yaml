# MorAL+ on the paper's terrain mix (issue 8): from the 5 ms flat-ground controller shipped until the
# 1 ms MorAL+ replaced it (stage 12 of moral_plus_flat, iteration 311: the same weights as that
# checkpoints/moral_plus/policy.pt), the four terrain families at the
# paper's lottery (flat 10 %, slope / stairs / hilly 30 % each) under the adaptive terrain curriculum
# (every configuration starts at SR 0.1: low slopes, few low steps), the full command ranges.
# Why from the flat controller: on this 2-core VM (about 5 M samples per hour) a from-scratch run
# took 32 M samples on flat ground alone; the flat gait is the curriculum's SR 0.1 starting point.
# Action std 0.15, between stage 12's 0.2 (the noise made part of its motion) and stage 13's 0.1.
# Everything else as stage 12 (512 envs x 32 steps, k_c 0.25, estimator trained apart).
name: moral_plus_terrain
env:
  variant: moral_plus
  terrain_kinds: [flat, slope, stairs, hilly]
  commands:
    range_fraction: 1.0
runner:
  num_envs: 512
  steps_per_env: 32
  workers: 2
  action_std: 0.15
  init_checkpoint: checkpoints/in_progress/moral_plus_flat_12/checkpoints/model_000311.pt
  checkpoint_every: 5
  keep_checkpoints: 3
  iterations: 3000
  mean_probe_every: 20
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
