# MorAL+ with a squared-error tracking term (issue 8; ours): moral_plus_1ms_desync's iteration 696
# (committed in checkpoints/in_progress/moral_plus_1ms_desync/) continued under that stage's settings,
# curricula continued, plus rewards.lin_vel_error -3: a per-step penalty 3 ||c_xy^des - v_xy||^2 (x dt),
# left alone by the penalty curriculum as the tracking terms are. 10 critic-only iterations first
# because the returns change. One factor against the desync stage.
# Why: most of the v_x RMSE over all samples is the step response to each command jump (ANYmal C: 85 %
# of its mean squared error lies in the first second of each command, A1 63 %; docs/training.md), and
# the paper's kernel 1 - tanh(4 e^2) is flat where a jump starts: its slope is 3 x 8 e sech^2(4 e^2),
# 6.4 per m/s at e = 0.3, 2.9 at 0.6, 0.03 at 1.0, so halving a large error quickly pays little. Twice
# the tracking weight (moral_plus_1ms_desync_track) doubled that slope without changing where it goes
# flat, and bought nothing. This term is the evaluations' own squared error: its slope 6 e grows with the
# error (1.8 at 0.3, 3.6 at 0.6, 6 at 1.0), so it pulls hardest right after a jump.
# Result (2026-12-24, session 36): 175 iterations (2.87 M samples, 1.09 h), not committed. No gain: the
# rollouts' mean squared planar error stayed at 0.035-0.042 m^2/s^2 (20-iteration windows), and on the 20
# probe segments (80 %, --seed 1) the mean of 125, 150, 175 scores v_x A1 0.124 / 0.094 / 0.077, ANYmal C
# 0.147 / 0.088 / 0.075 (all / settled / offset; one fall) against the start's 0.121 / 0.089 / 0.072 and
# 0.139 / 0.072 / 0.053, the unsettled part unchanged (docs/training.md, "Paying the evaluations' own
# squared error").
name: moral_plus_1ms_error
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
  lin_vel_error: -3.0
  only_positive_rewards: false
ppo:
  num_mini_batches: 4
  learning_rate: 1.0e-4
penalty_curriculum:
  initial_penalty_scale: 0.25
  exponent: 1.0
