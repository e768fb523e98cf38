# MorAL+ on the full command ranges (issue 8, Next item 3; ours): the desync stage (moral_plus_1ms_desync)
# continued from its committed 696, curricula continued (runner.init_curricula), with
# env.commands.range_fraction 1.0 instead of 0.8 and its settings otherwise (desynchronised command
# changes, 1 ms, std 0.1, 512 envs x 32 steps, learning rate 1e-4). The critic reads what it read, so it
# carries over without a warm-up.
# Why: the shipped MorAL+ (the mean of the desync stage's 350-500) falls in 8 of 100 full-range segments
# on ANYmal C (SR* 0.92) and tracks v_x 0.202 there against 0.149 at 80 %; it never trained beyond 80 %.
# Result (2026-12-24, session 38; not shipped, not committed): 154 iterations, 2.52 M samples, 1.62 h. On the 20
# probe segments (--seed 1; v_x RMSE all / settled) the mean of 75, 100, 125, 150 tracks worse than the shipped
# mean at 80 % (A1 0.126 / 0.093 against 0.116 / 0.080, ANYmal C 0.140 / 0.078 against 0.137 / 0.063) and over the
# full ranges no better (A1 0.176 / 0.138 against 0.168 / 0.117, ANYmal C 0.180 / 0.101 against 0.187 / 0.097);
# on 60 full-range ANYmal C segments (--seed 2) it falls in 3 against the shipped mean's 7. Its members are
# every 25th model file (runner.keep_models_every, as the run kept them); docs/training.md, "The full ranges
# from the desync stage".
name: moral_plus_1ms_full
env:
  variant: moral_plus
  simulation:
    time_step: 0.001
  terrain_kinds: [flat]
  commands:
    range_fraction: 1.0
    turn_fraction: 0.1
    first_change_random: true
runner:
  num_envs: 512
  steps_per_env: 32
  workers: 2
  action_std: 0.1
  init_checkpoint: checkpoints/in_progress/moral_plus_1ms_desync/checkpoints/model_000696.pt
  init_curricula: true
  checkpoint_every: 5
  keep_checkpoints: 3
  keep_models_every: 25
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
