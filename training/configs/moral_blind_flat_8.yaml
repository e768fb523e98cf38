# MorAL_blind, stage 8 (issue 8): from stage 7's iteration 442 (the shipped checkpoints/moral_blind/),
# everything as stage 7 except that the training commands are redrawn every 2 s instead of 4 s.
# Why: stage 7 meets the SR* target but its v_x RMSE is 0.165 / 0.186 m/s (A1 / ANYmal C, target
# 0.10), three quarters of it in the first second after each of the evaluation's 4 s command jumps
# (its robots reach 63 % of a new command after 0.4-0.55 s). The tracking terms already dominate the
# per-step reward (k_c 0.25 leaves the penalties at a seventh of it), so the response is not held back
# by a penalty; redrawing twice as often doubles the share of the training return earned in the step
# responses, and trains more of them from a moving start (reversals). The evaluations still jump
# every 4 s.
name: moral_blind_flat_8
env:
  variant: moral_blind
  terrain_kinds: [flat]
  commands:
    range_fraction: 0.8
    resample_period: 2.0
runner:
  num_envs: 512
  steps_per_env: 32
  workers: 2
  action_std: 0.1
  init_checkpoint: checkpoints/in_progress/moral_blind_flat_7/checkpoints/model_000442.pt
  checkpoint_every: 5
  keep_checkpoints: 3
  iterations: 3000
  mean_probe_every: 20
rewards:
  only_positive_rewards: false
ppo:
  num_mini_batches: 4
  learning_rate: 1.0e-4
penalty_curriculum:
  initial_penalty_scale: 0.25
  exponent: 1.0
