# MorAL_blind, stage 12 (issue 8): from stage 8's iteration 462, everything as stage 8 (commands
# redrawn every 2 s, 80 % of the ranges, action std 0.1, k_c 0.25, the air-time term's 25 ms
# contact-flicker filter) plus our swing-height reward (rewards.swing_height, not the paper's;
# systems/reward_terms.py): at each counted touchdown under a moving command, min(a / h_t, 1) for the
# swing's apex a, h_t a quarter of the nominal standing height (A1 7.5 cm, ANYmal C 14 cm).
# Why: the shipped controllers tap (8-20 losses of contact per foot per second, 20-30 ms, 1 cm high),
# and every penalty tried against that so far (stages 9, 10, 11: a clearance penalty, counting the
# taps, the gait terms at the paper's full weight) was escaped by moving less. A reward paid per
# swing for its height cannot be escaped that way: not moving earns nothing. Weight 6, air_time's,
# so that a swing of full height is worth more than its air-time cost (6 (T - 0.5)) at any duration,
# while a counted 30 ms swing 1 cm high still nets 6 (0.13 - 0.47) < 0; taps under the filter are
# neither charged nor paid, as in stage 8.
name: moral_blind_flat_12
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
  init_checkpoint: checkpoints/in_progress/moral_blind_flat_8/checkpoints/model_000462.pt
  checkpoint_every: 5
  keep_checkpoints: 3
  iterations: 3000
  mean_probe_every: 20
rewards:
  only_positive_rewards: false
  swing_height: 6.0
ppo:
  num_mini_batches: 4
  learning_rate: 1.0e-4
penalty_curriculum:
  initial_penalty_scale: 0.25
  exponent: 1.0
