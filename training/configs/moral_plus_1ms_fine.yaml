# MorAL+ with a narrow tracking kernel beside the paper's (issue 8; ours): moral_plus_1ms_desync's iteration
# 696 continued under its settings, curricula continued, plus rewards.lin_vel_fine 1.5 (the per-step reward
# 1.5 exp(-||c_xy^des - v_xy||^2 / 0.1^2), x dt, which the penalty curriculum leaves alone), 10 critic-only
# iterations first because the returns change. One factor against moral_plus_1ms_desync.
# Why: the settled v_x error is mostly a constant offset per command, and the paper's kernel 1 - tanh(4 e^2)
# is flat where it lives (at e = 0.07 m/s it pays 2 % less than at 0, slope 3 x 0.56 per m/s); twice its
# weight (moral_plus_1ms_desync_track) doubled that slope and did not shrink the offset. This kernel pays
# 39 % less at 0.07 (slope 1.5 x 8.6 per m/s, eight times the paper's) and nothing within a jump.
# Result (2026-12-25, session 39): 151 iterations (2.47 M samples, 1.6 h), not committed, not shipped. The
# rollouts' mean lin_vel_fine kernel stayed at 0.38-0.42 over 30-iteration windows (0.39 in the first), and
# on the 20 probe segments (80 %, --seed 1; v_x all / settled / offset) the mean of 100, 125, 150 scores
# A1 0.127 / 0.093 / 0.075, ANYmal C 0.144 / 0.077 / 0.057, against the 696's 0.121 / 0.089 / 0.072 and
# 0.139 / 0.072 / 0.053 and the shipped mean's 0.116 / 0.080 / 0.064 and 0.137 / 0.063 / 0.042
# On 40 segments with --seed 2 the mean of 75-150: A1 0.141 / 0.103 / 0.087, ANYmal C 0.158 / 0.087 / 0.066
# against the shipped mean's 0.132 / 0.089 / 0.072 and 0.148 / 0.065 / 0.039 (docs/training.md, "A narrow
# tracking kernel").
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
