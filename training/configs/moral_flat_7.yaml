# MorAL, stage 7 (issue 8): from stage 6's best probe (iteration 80), the penalty terms raised towards the
# paper's weights: k_c = 0.25 ** (0.99 ** i), 0.60 at iteration 100, 0.83 at 200, 0.93 at 300 (stages 1-6
# held it at 0.25); everything else as stage 6 (A1 only, 80 % of the command ranges, std 0.1, 512 envs x
# 32 steps, lr 1e-4); the mean probed every 10 iterations, the best probe kept.
# Why: stage 6's mean tracks (0.83 of the commanded planar speed, yaw 0.78, probe score 0.81 at 80) but
# at 0.55 m/s and more straight ahead it bounds: the base drops from 0.27 to 0.14-0.16 m and pitches 15
# degrees every 0.4 s, below half the nominal height, which every evaluation counts as a fall (training
# terminates only on non-foot contact and self-collision, as the paper does). At k_c 0.25 the base-height
# and orientation penalties are a quarter of the paper's; the paper trains with all of them.
name: moral_flat_7
env:
  variant: moral
  robots: [a1]
  terrain_kinds: [flat]
  commands:
    range_fraction: 0.8
runner:
  num_envs: 512
  steps_per_env: 32
  workers: 2
  action_std: 0.1
  init_checkpoint: checkpoints/in_progress/moral_flat_6/checkpoints/model_000080.pt
  checkpoint_every: 5
  keep_checkpoints: 3
  iterations: 3000
  mean_probe_every: 10
rewards:
  only_positive_rewards: false
ppo:
  num_mini_batches: 4
  learning_rate: 1.0e-4
penalty_curriculum:
  initial_penalty_scale: 0.25
  exponent: 0.99
