# MorAL+ on desynchronised command changes (issue 8; ours): the shipped MorAL+ (moral_plus_1ms_std01's 161,
# checkpoints/moral_plus/) continued under its own settings, curricula continued (runner.init_curricula),
# with env.commands.first_change_random: each episode's first command change at a seeded random control
# tick within the first resample_period, so the 512 environments do not all change their commands at the
# same 4 s marks and every batch holds every phase of the command intervals (legged_gym draws its
# environments' first episode lengths at random for the same reason). The actor and the estimator both
# train (the estimator at its 1e-4).
# Why: under synchronised changes a batch is either all steady tracking or all step responses, and the
# estimator's training RMSE swings 0.085 -> 0.19-0.26 m/s between the two (moral_plus_1ms_estimator).
# Result (2026-12-24): 208 iterations in session 32, resumed to 403 in session 33 and to 696 in session 34
# (11.40 M samples, 4.78 h), committed resumable in checkpoints/in_progress/moral_plus_1ms_desync/ with every
# 25th model file (its README has the probes). The estimator's training RMSE keeps its mean (0.107-0.117) with
# a third of the swing. Single checkpoints swing from probe to probe (ANYmal C's settled v_x 0.083 / 0.125 /
# 0.095 at 208 / 275 / 300); the mean of the weights of the seven checkpoints 350, 375, ..., 500 (ppal export
# --average) is the shipped MorAL+ (checkpoints/moral_plus/): on 40 fresh probe segments (80 %, --seed 2) v_x
# RMSE A1 0.132, ANYmal C 0.148 over all samples (the mean of 225-350 shipped before it: 0.133, 0.161; the
# 161: 0.139, 0.172), settled 0.089, 0.065 (0.088, 0.087; 0.093, 0.090), falls 0 / 1 (1 / 1; 0 / 2).
name: moral_plus_1ms_desync
env:
  variant: moral_plus
  simulation:
    time_step: 0.001
  terrain_kinds: [flat]
  commands:
    range_fraction: 0.8
    turn_fraction: 0.1
    first_change_random: true
runner:
  num_envs: 512
  steps_per_env: 32
  workers: 2
  action_std: 0.1
  init_checkpoint: checkpoints/in_progress/moral_plus_1ms_std01/checkpoints/model_000161.pt
  init_curricula: true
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
