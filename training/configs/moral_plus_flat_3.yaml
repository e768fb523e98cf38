# Stage 3 of the MorAL+ flat-ground controller (issue 8): stage 2's networks (iteration 156) under a
# curriculum on the penalty terms (training/curriculum/penalties.py: k_c of Hwangbo et al. 2019 /
# Lee et al. 2020, which this line of ANYmal work builds on).
# Why: after 2.4 M + 0.96 M samples the policy stands and balances but does not move at all: the
# fraction of the commanded speed it achieves (tracking/planar_speed_ratio) is 0.00-0.02 on A1,
# Aliengo and ANYmal C. Every motion that could become a gait pays joint-position, smoothness, slip and
# air-time penalties before it earns tracking reward. k_c starts at 0.3 and grows as
# 0.3 ** (0.997 ** iteration): 0.5 after ~170 iterations, 0.73 after 450, 0.9 after ~800.
# Everything else is stage 2's (fixed action std 0.25, unclipped per-step reward, 96 x 64 samples
# per iteration, starting learning rate 1e-4).
name: moral_plus_flat_3
env:
  variant: moral_plus
  terrain_kinds: [flat]
runner:
  num_envs: 96
  steps_per_env: 64
  workers: 2
  action_std: 0.25
  init_checkpoint: checkpoints/in_progress/moral_plus_flat_2/checkpoints/model_000156.pt
  checkpoint_every: 10
  keep_checkpoints: 3
  iterations: 3000
rewards:
  only_positive_rewards: false
ppo:
  num_mini_batches: 4
  estimator_training: joint  # as it ran (before the 'separate' default, training/ppo.py)
  learning_rate: 1.0e-4
penalty_curriculum:
  initial_penalty_scale: 0.3
  exponent: 0.997
