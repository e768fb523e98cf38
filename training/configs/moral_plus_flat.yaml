# MorAL+ on flat ground over the four training references: the first controller to ship (issue 8).
# Sized for a small machine: 64 environments x 48 steps (3 072 samples) per iteration instead of the
# paper's 450 x 120, so the policy is updated every few seconds on 2 cores.
# Action noise std 0.25 (0.15 rad of q_des): with 0.4 even a pose-holding actor drops a knee within 0.5 s.
name: moral_plus_flat
env:
  variant: moral_plus
  terrain_kinds: [flat]
runner:
  num_envs: 64
  steps_per_env: 48
  workers: 2
  action_std: 0.25
  checkpoint_every: 20
  keep_checkpoints: 3
ppo:
  num_mini_batches: 4
  estimator_training: joint  # as it ran (before the 'separate' default, training/ppo.py)
