# Stage 9 of the MorAL+ flat-ground controller (issue 8): stage 8's networks (iteration 220) on 80 % of the
# command ranges (stage 8: 60 %, the evaluations: 80 % and 100 %) with action std 0.2 (stage 8: 0.3).
# Everything else is stage 8's: 512 environments x 32 steps, k_c held at 0.25.
# Why: stage 8 (std 0.3) raised the fraction of the commanded planar speed achieved from 0.38 to 0.65 in
# 220 iterations. Run without the noise, its networks walk A1 through the demo (forward 0.68 m/s for 0.6,
# turn 0.91 rad/s for 1.0, no fall) but leave nominal Aliengo and two of three sampled Aliengos standing:
# the mean action relies on the noise to take the first step. Less noise makes the mean do the walking.
name: moral_plus_flat_9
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
  init_checkpoint: checkpoints/in_progress/moral_plus_flat_8/checkpoints/model_000220.pt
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
