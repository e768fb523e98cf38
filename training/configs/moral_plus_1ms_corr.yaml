# MorAL+ exploring with correlated action noise while paying the squared error (issue 8; ours):
# moral_plus_1ms_desync's iteration 696 (committed in checkpoints/in_progress/moral_plus_1ms_desync/)
# continued under that stage's settings, curricula continued, with runner.action_noise_correlation 0.9
# (AR(1) noise of the same std 0.1, correlation time 95 ms instead of one 10 ms control period) and
# rewards.lin_vel_error -3 (moral_plus_1ms_error's term). 10 critic-only iterations first.
# Why: neither the squared-error term at white std 0.1 (moral_plus_1ms_error, _error10) nor a lead on
# the command (asking for up to twice a jump for 0.1-0.3 s, docs/training.md "A lead on the command")
# made the step response faster, so the actor's gait itself accelerates no faster; white noise at
# 100 Hz averages out within a stride and so barely tries a different acceleration. Correlated noise
# tries whole leg motions for a tenth of a second, which is what a faster response is made of.
# Result (2026-12-24, session 37): 133 iterations (2.18 M samples, 1.14 h), not committed. No gain: the
# rollouts' mean squared planar error stayed at 0.044-0.048 m^2/s^2 (20-iteration windows; 0.049 in the
# first, critic-only one), and on the 20 probe segments (80 %, --seed 1) the mean of 75, 100, 125 scores
# v_x A1 0.119 / 0.076 / 0.055, ANYmal C 0.153 / 0.084 / 0.061 with 2 falls (all / settled / offset)
# against the start's 0.121 / 0.089 / 0.072 and 0.139 / 0.072 / 0.053; the unsettled part grew (A1
# 0.0097 against 0.0088, ANYmal C 0.0182 against 0.0154) (docs/training.md, "Correlated exploration").
name: moral_plus_1ms_corr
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
  action_noise_correlation: 0.9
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
