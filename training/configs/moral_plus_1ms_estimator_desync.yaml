# MorAL+ estimator fine-tune on desynchronised command changes (issue 8; ours): moral_plus_1ms_estimator.yaml
# (the shipped 161, its actor frozen by runner.critic_warmup_iterations over the whole run, the estimator's
# Adam at 1e-3, curricula continued) with env.commands.first_change_random: each episode's first command
# change at a seeded random control tick within the first resample_period, so a batch holds every phase
# of the command intervals instead of all 512 environments changing together every 4 s.
# Why: moral_plus_1ms_estimator (synchronised) got worse in evaluation, its estimator's training RMSE at
# 0.19-0.26 m/s in the iterations that held a change against 0.085 between them: at 1e-3 it followed the
# phase of the changes. This stage tests whether the phase lock was the cause.
# Result (2026-12-24, 75 iterations, 1.23 M samples, 0.62 h beside another run; not committed): no. The
# training RMSE no longer swings with the changes (0.11-0.13 m/s every iteration) but does not fall, and
# on the 20 probe segments (80 %, --seed 1) v_x RMSE all / settled / offset and e_x went, A1:
# 161 0.125 / 0.088 / 0.071, 0.093 -> 40 0.127 / 0.092 / 0.077, 0.094 -> 75 0.139 / 0.111 / 0.097, 0.089;
# ANYmal C: 0.157 / 0.079 / 0.060, 0.107 -> 40 0.158 / 0.093 / 0.074, 0.118 -> 75 0.168 / 0.092 / 0.078, 0.113.
# A1's estimate got better and its tracking worse with the actor unchanged: the frozen actor is tuned to
# the estimator it trained with, so the two have to move together (moral_plus_1ms_desync).
name: moral_plus_1ms_estimator_desync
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
  critic_warmup_iterations: 3000
  checkpoint_every: 5
  keep_checkpoints: 3
  iterations: 3000
  mean_probe_every: 20
rewards:
  only_positive_rewards: false
ppo:
  num_mini_batches: 4
  learning_rate: 1.0e-4
  estimator_learning_rate: 1.0e-3
penalty_curriculum:
  initial_penalty_scale: 0.25
  exponent: 1.0
