# MorAL+ with twice the paper's linear-velocity tracking weight (issue 8; ours): moral_plus_1ms_desync
# (the shipped 161 continued under its own settings, curricula continued, desynchronised command changes)
# with rewards.lin_vel 6.0 instead of the paper's 3.0, and 10 critic-only iterations first because the
# returns change scale. One factor against moral_plus_1ms_desync, run beside it.
# Why: the settled v_x error is mostly a constant offset per command (A1 0.073 of 0.093, ANYmal C 0.065
# of 0.086; ANYmal C's a shortfall of about 6 % of the command that is the actor's). The kernel
# 1 - tanh(4 e^2) is flat near e = 0 (slope 8 e: 0.5 per m/s at e = 0.06), so a small offset costs little
# against the penalties; doubling the weight doubles that slope without changing where it flattens, so
# the step response keeps its gradient too.
# Result (2026-12-24, 137 iterations, 2.24 M samples, 1.16 h beside moral_plus_1ms_desync; not committed):
# no gain. On the 20 probe segments (80 %, --seed 1), v_x RMSE all / settled / offset, A1: 161 0.125 /
# 0.088 / 0.071 -> 50 0.137 / 0.106 / 0.093 (one fall) -> 85 0.127 / 0.101 / 0.087 -> 137 0.124 / 0.090 /
# 0.072; ANYmal C: 0.157 / 0.079 / 0.060 -> 0.165 / 0.091 / 0.072 -> 0.151 / 0.080 / 0.062 -> 0.158 /
# 0.091 / 0.074: twice the pull did not shrink the offset in 137 iterations.
name: moral_plus_1ms_desync_track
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
  critic_warmup_iterations: 10
  checkpoint_every: 5
  keep_checkpoints: 3
  iterations: 3000
  mean_probe_every: 20
rewards:
  lin_vel: 6.0
  only_positive_rewards: false
ppo:
  num_mini_batches: 4
  learning_rate: 1.0e-4
penalty_curriculum:
  initial_penalty_scale: 0.25
  exponent: 1.0
