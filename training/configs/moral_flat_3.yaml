# MorAL, stage 3 (issue 8): from stage 2's iteration 357, the action std lowered 0.4 -> 0.15, everything
# else as stage 2 (A1 only, 40 % of the command ranges, 512 envs x 32 steps, k_c 0.25, lr 1e-4).
# Why: under std 0.4 the noisy rollouts kept improving (0.03 -> 0.63 of the commanded planar speed, yaw
# 0.13 -> 0.74) while the policy mean, which simulate, evaluate and a robot run, peaked at 0.60-0.63
# (iterations 220-240) and fell back to 0.23-0.28 (300-340): PPO maximises the return under the noise.
# MorAL_blind's stage 4 (std 0.15) is where its mean took over the gait (0.08 -> 0.38 in 188 iterations).
name: moral_flat_3
env:
  variant: moral
  robots: [a1]
  terrain_kinds: [flat]
  commands:
    range_fraction: 0.4
runner:
  num_envs: 512
  steps_per_env: 32
  workers: 2
  action_std: 0.15
  init_checkpoint: checkpoints/in_progress/moral_flat_2/checkpoints/model_000357.pt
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
