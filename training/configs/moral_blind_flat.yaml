# MorAL_blind on flat ground over the four training references, from scratch (issue 8), with what the
# MorAL+ stages taught (docs/training.md): 512 environments x 32 steps, action std 0.25 (0.4 drops a
# fresh actor's knee and swamps the mean action), 40 % of the command ranges first (the tracking kernel
# saturates for large errors), penalties held at k_c 0.25, the per-step reward clipped at zero while the
# policy learns to stand (the default), and the estimator trained apart from the first iteration (the
# default, ppo.estimator_training: separate), so the actor never learns to read a command-like v*.
name: moral_blind_flat
env:
  variant: moral_blind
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
