# MorAL_blind, stage 11 (issue 8): from stage 10's iteration 76, everything as stage 10 (every loss of
# foot contact counted by the air-time term, commands every 2 s, 80 % of the ranges, action std 0.1,
# k_c 0.25) except that the two terms that shape the gait, air time and foot slip, get four times the
# paper's weights (24 and -1), which with k_c 0.25 is the paper's weight in effect for these two and a
# quarter of it still for the other penalties.
# Why: in stage 10's 76 iterations the gait did not change (A1 at 0.6 m/s: 16-20 losses of contact
# per foot per second, median 20-30 ms, about 1 cm high, as at its start) although those taps now
# cost 0.0033 per step against a trot's ~0.0003: a tenth of the tracking reward was not enough of a
# gradient. Slip is raised with air time so that sliding the feet, stage 9's escape from a clearance
# penalty, does not become the cheap way to avoid touchdowns. At this gait's rates the taps then cost
# about 0.013 per step and its slip 0.0046, against 0.027 of lin_vel; standing still would lose about
# 0.017 of tracking, a trot with 0.3 s swings would cost about 0.001 of air time.
name: moral_blind_flat_11
env:
  variant: moral_blind
  terrain_kinds: [flat]
  commands:
    range_fraction: 0.8
    resample_period: 2.0
runner:
  num_envs: 512
  steps_per_env: 32
  workers: 2
  action_std: 0.1
  init_checkpoint: checkpoints/in_progress/moral_blind_flat_10/checkpoints/model_000076.pt
  checkpoint_every: 5
  keep_checkpoints: 3
  iterations: 3000
  mean_probe_every: 20
rewards:
  only_positive_rewards: false
  air_time_min_swing: 0.0
  air_time: 24.0
  foot_slip: -1.0
ppo:
  num_mini_batches: 4
  learning_rate: 1.0e-4
penalty_curriculum:
  initial_penalty_scale: 0.25
  exponent: 1.0
