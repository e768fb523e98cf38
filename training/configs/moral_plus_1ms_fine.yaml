# MorAL+ with a narrow tracking kernel beside the paper's (issue 8; ours): moral_plus_1ms_desync's iteration
# 696 continued under its settings, curricula continued, plus rewards.lin_vel_fine 1.5 (the per-step reward
# 1.5 exp(-||c_xy^des - v_xy||^2 / 0.1^2), x dt, which the penalty curriculum leaves alone), 10 critic-only
# iterations first because the returns change. One factor against moral_plus_1ms_desync.
# Why: the settled v_x error is mostly a constant offset per command, and the paper's kernel 1 - tanh(4 e^2)
# is flat where it lives (at e = 0.07 m/s it pays 2 % less than at 0, slope 3 x 0.56 per m/s); twice its
# weight (moral_plus_1ms_desync_track) doubled that slope and did not shrink the offset. This kernel pays
# 39 % less at 0.07 (slope 1.5 x 8.6 per m/s, eight times the paper's) and nothing within a jump.
name: moral_plus_1ms_fine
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
  init_checkpoint: checkpoints/in_progress/moral_plus_1ms_desync/checkpoints/model_000696.pt
  init_curricula: true
  critic_warmup_iterations: 10
  checkpoint_every: 5
  keep_checkpoints: 3
  keep_models_every: 25
  iterations: 3000
  mean_probe_every: 20
rewards:
  lin_vel_fine: 1.5
  lin_vel_fine_sigma: 0.1
  only_positive_rewards: false
ppo:
  num_mini_batches: 4
  learning_rate: 1.0e-4
penalty_curriculum:
  initial_penalty_scale: 0.25
  exponent: 1.0
