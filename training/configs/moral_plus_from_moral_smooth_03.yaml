# MorAL+ from MorAL, std04's iteration 269 with the smoothness loss on the policy mean at coef 0.3
# (ppo.action_smoothness_coef; ours) instead of moral_plus_from_moral_smooth.yaml's 2.0, which made the
# mean stop walking on every robot within 20 iterations (probe 0.02 of the commanded speed at 20).
# Everything else as std04. A weaker pull, to see whether the heavy robots' vibrating steps slow into
# strides rather than stop.
# Result (62 iterations, 1.02 M samples): the probe mean fell slowly (0.29 -> 0.19), A1's hind legs kept
# vibrating at 11-14.5 Hz, the nominal heavy robots stand (checkpoints/in_progress/moral_plus_from_moral_smooth/,
# try c03_269).
name: moral_plus_from_moral_smooth_03
env:
  variant: moral_plus
  terrain_kinds: [flat]
  commands:
    range_fraction: 0.8
runner:
  num_envs: 512
  steps_per_env: 32
  workers: 2
  action_std: 0.4
  init_checkpoint: checkpoints/in_progress/moral_plus_from_moral_std04/checkpoints/model_000269.pt
  checkpoint_every: 5
  keep_checkpoints: 3
  iterations: 3000
  mean_probe_every: 20
rewards:
  only_positive_rewards: false
ppo:
  num_mini_batches: 4
  learning_rate: 1.0e-4
  action_smoothness_coef: 0.3
penalty_curriculum:
  initial_penalty_scale: 0.25
  exponent: 1.0
