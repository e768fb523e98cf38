# MorAL_blind, stage 13 (issue 8): from stage 12's iteration 104, everything as stage 12 except the
# swing-height reward's weight 6 -> 24 (rewards.swing_height; ours, systems/reward_terms.py).
# Why: at weight 6 (times k_c 0.25) the term paid 0.0015 per step against 0.027 of lin_vel, and in
# 104 iterations it rose by a sixth (0.00144 -> 0.00169) with the gait unchanged (A1 at 0.6 m/s:
# 17-21 losses of contact per foot per second, 20-30 ms, 1 cm high). Four times the weight makes a
# swing of full height worth 24 against its air-time cost of at most 3; the price: a counted 30 ms
# swing 1 cm high now nets 24 x 0.13 - 6 x 0.47 = +0.3 instead of -2, so more counted taps pay a
# little too (watch the swings per second and their apex, not only the term).
name: moral_blind_flat_13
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
  init_checkpoint: checkpoints/in_progress/moral_blind_flat_12/checkpoints/model_000104.pt
  checkpoint_every: 5
  keep_checkpoints: 3
  iterations: 3000
  mean_probe_every: 20
rewards:
  only_positive_rewards: false
  swing_height: 24.0
ppo:
  num_mini_batches: 4
  learning_rate: 1.0e-4
penalty_curriculum:
  initial_penalty_scale: 0.25
  exponent: 1.0
