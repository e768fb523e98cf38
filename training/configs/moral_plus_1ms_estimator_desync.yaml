# MorAL+ estimator fine-tune on desynchronised command changes (issue 8; ours): moral_plus_1ms_estimator.yaml
# (the shipped 161, its actor frozen by runner.critic_warmup_iterations over the whole run, the estimator's
# Adam at 1e-3, curricula continued) with env.commands.first_change_random: each episode's first command
# change at a seeded random control tick within the first resample_period, so a batch holds every phase
# of the command intervals instead of all 512 environments changing together every 4 s.
# Why: moral_plus_1ms_estimator (synchronised) got worse in evaluation, its estimator's training RMSE at
# 0.19-0.26 m/s in the iterations that held a change against 0.085 between them: at 1e-3 it followed the
# phase of the changes. This stage tests whether the phase lock was the cause.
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
