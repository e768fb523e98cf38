# MorAL_blind, stage 9 (issue 8): from stage 8's iteration 310, everything as stage 8 (commands
# redrawn every 2 s, 80 % of the ranges, action std 0.1, k_c 0.25) plus our swing-foot clearance
# term (rewards.foot_clearance, not the paper's; systems/reward_terms.py).
# Why: the shipped flat controllers shuffle. MorAL_blind's swing feet stay under 1-1.4 cm 90 % of
# the time and never pass 3.3 cm (A1 and ANYmal C at 0.6 m/s), so on the stair grid their feet
# catch the edges from 1 cm steps on; the paper puts its own stair failures down to the missing
# clearance term. Target: a quarter of the nominal standing height (A1 7.5 cm, ANYmal C 14 cm).
# Weight -2, times k_c 0.25: about 0.4 per second for that shuffle against up to 4.5 per second of
# tracking reward.
name: moral_blind_flat_9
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
  init_checkpoint: checkpoints/in_progress/moral_blind_flat_8/checkpoints/model_000310.pt
  checkpoint_every: 5
  keep_checkpoints: 3
  iterations: 3000
  mean_probe_every: 20
rewards:
  only_positive_rewards: false
  foot_clearance: -2.0
  foot_clearance_height: 0.25
ppo:
  num_mini_batches: 4
  learning_rate: 1.0e-4
penalty_curriculum:
  initial_penalty_scale: 0.25
  exponent: 1.0
