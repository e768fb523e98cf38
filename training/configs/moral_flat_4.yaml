# MorAL, stage 4 (issue 8): from stage 3's iteration 183, 60 % of the command ranges (stage 3: 40 %),
# everything else as stage 3 (A1 only, std 0.15, 512 envs x 32 steps, k_c 0.25, lr 1e-4); the policy
# mean probed every 10 iterations and its best probe kept (runner.keep_best).
# Why: stage 3's mean took over the gait (0.30 -> 0.73-0.75 of the commanded planar speed, yaw 0.34 ->
# 0.59-0.62) and levelled off over iterations 140-180, with the rollouts at 0.74 / 0.76. MorAL_blind widened
# its ranges at the same point (stages 5-6: 40 -> 60 -> 80 %), and the evaluations command up to 80 %.
name: moral_flat_4
env:
  variant: moral
  robots: [a1]
  terrain_kinds: [flat]
  commands:
    range_fraction: 0.6
runner:
  num_envs: 512
  steps_per_env: 32
  workers: 2
  action_std: 0.15
  init_checkpoint: checkpoints/in_progress/moral_flat_3/checkpoints/model_000183.pt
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
  exponent: 1.0
