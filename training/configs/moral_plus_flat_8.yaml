# Stage 8 of the MorAL+ flat-ground controller (issue 8): stage 7's networks (iteration 377) on 60 % of the
# command ranges (stage 7: 40 %) with action std 0.3 (stage 7: 0.4). Everything else is stage 7's:
# 512 environments x 32 steps, k_c held at 0.25.
# Why: in stage 7 the fraction of the commanded planar speed achieved rose from 0.10 to 0.46 and then sat
# at 0.45-0.47 for its last 80 iterations, while 88 % of the episodes that ended were falls. The deterministic
# policy walked the demo without falling, so the falls come from the exploration noise: std 0.4 is
# 0.24 rad per joint per step (q_des = q^n + 0.6 a), legged_gym's initial noise. The evaluations command
# up to 80 % of the ranges; 60 % is the step towards them.
name: moral_plus_flat_8
env:
  variant: moral_plus
  terrain_kinds: [flat]
  commands:
    range_fraction: 0.6
runner:
  num_envs: 512
  steps_per_env: 32
  workers: 2
  action_std: 0.3
  init_checkpoint: checkpoints/in_progress/moral_plus_flat_7/checkpoints/model_000377.pt
  checkpoint_every: 5
  keep_checkpoints: 3
  iterations: 3000
rewards:
  only_positive_rewards: false
ppo:
  num_mini_batches: 4
  estimator_training: joint  # as it ran (before the 'separate' default, training/ppo.py)
  learning_rate: 1.0e-4
penalty_curriculum:
  initial_penalty_scale: 0.25
  exponent: 1.0
