# MorAL, stage 1 (issue 8): from scratch, A1 only (the paper's single reference), blind actor and
# perceptive critic, flat ground. MorAL_blind's stage 1 recipe (moral_blind_flat.yaml) with the
# estimator trained apart from the first iteration (estimator_training: separate, the default), so
# the actor never learns to read a command-like v* (docs/training.md, "What we learned"):
# 512 envs x 32 steps, 40 % of the command ranges, action std 0.25, the per-step reward clipped at 0
# so that a fresh policy learns to stand before the penalties teach it to end episodes early, and
# the penalty scale k_c held at 0.25.
name: moral_flat
env:
  variant: moral
  robots: [a1]
  terrain_kinds: [flat]
  commands:
    range_fraction: 0.4
runner:
  num_envs: 512
  steps_per_env: 32
  workers: 2
  action_std: 0.25
  checkpoint_every: 5
  keep_checkpoints: 3
  iterations: 3000
ppo:
  num_mini_batches: 4
penalty_curriculum:
  initial_penalty_scale: 0.25
  exponent: 1.0
