# MorAL+ with a squared-error tracking term at 10 instead of 3 (issue 8; ours): moral_plus_1ms_desync's
# iteration 696 continued under its settings, curricula continued, plus rewards.lin_vel_error -10 (the
# per-step penalty 10 ||c_xy^des - v_xy||^2, x dt, which the penalty curriculum leaves alone), 10
# critic-only iterations first. One factor against moral_plus_1ms_error (-3).
# Why: at -3 (175 iterations) the rollouts' mean squared planar error stayed at 0.035-0.041 m^2/s^2 and
# the probes' step response did not get faster, so this asks whether the response moves at all when the
# term outweighs the tanh kernel through the whole of a jump (its slope 20 e: 6 per m/s at e = 0.3, 12 at
# 0.6, against the kernel's 6.4 and 2.9).
# Result (2026-12-24, session 36): 101 iterations (1.65 M samples, 0.69 h), not committed. No gain either:
# the rollouts' squared error stayed at 0.035-0.041, and on the 20 probe segments the mean of 50, 75, 100
# scores v_x A1 0.126 / 0.093 / 0.074, ANYmal C 0.142 / 0.081 / 0.066 (one fall), the unsettled part
# unchanged (docs/training.md, "Paying the evaluations' own squared error").
name: moral_plus_1ms_error10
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
  lin_vel_error: -10.0
  only_positive_rewards: false
ppo:
  num_mini_batches: 4
  learning_rate: 1.0e-4
penalty_curriculum:
  initial_penalty_scale: 0.25
  exponent: 1.0
