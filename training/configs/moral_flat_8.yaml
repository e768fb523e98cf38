# MorAL, stage 8 (issue 8): from stage 7's best probe (iteration 80, the shipped checkpoints/moral/),
# training episodes also end as falls where the evaluations end segments: the base below half its
# nominal standing height or tilted over 30 degrees (env.terminate_on_posture, a departure from the
# paper, which ends episodes on non-foot contact and self-collision only). k_c held at 0.54, stage 7's
# value at iteration 80 (0.25 ** (0.99 ** 80)); everything else as stage 7 (A1 only, 80 % of the
# command ranges, std 0.1, 512 envs x 32 steps, lr 1e-4, the mean probed every 10 iterations).
# Why: from stage 6 on the mean bounds at 0.55 m/s and more straight ahead, the nominal A1's base
# dipping to 0.13-0.16 m (the fall line is 0.149) every 0.4 s and recovering; training never called
# that a fall, so nothing taught it otherwise, and raising k_c towards 1 (stage 7) moved the dips
# 1-2 cm. Every one of the shipped MorAL's 53 falls in 100 evaluation segments was that dip.
name: moral_flat_8
env:
  variant: moral
  robots: [a1]
  terrain_kinds: [flat]
  terminate_on_posture: true
  commands:
    range_fraction: 0.8
runner:
  num_envs: 512
  steps_per_env: 32
  workers: 2
  action_std: 0.1
  init_checkpoint: checkpoints/in_progress/moral_flat_7/checkpoints/model_000080.pt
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
  initial_penalty_scale: 0.54
  exponent: 1.0
