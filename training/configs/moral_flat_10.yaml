# MorAL, stage 10 (issue 8): from stage 9's best probe (iteration 120), training episodes end when the
# base drops below 0.55 of its nominal standing height (env.posture_min_height; stages 8-9: 0.5, the
# evaluations' line, which does not move); everything else as stage 9 (std 0.05, k_c 0.54, A1 only, 80 %
# of the command ranges).
# Why: under posture termination at the evaluations' line stage 9's falls levelled at 0.7-0.9 per
# simulated minute in the rollouts and 0.04-0.17 per probe environment in 4 s; the lowest points on
# straight_forward.yaml sat 1 cm under the line. A line 1.5 cm higher (0.164 m on the nominal A1) makes
# every near-miss a fall in training and so trains a margin above the evaluations' line.
name: moral_flat_10
env:
  variant: moral
  robots: [a1]
  terrain_kinds: [flat]
  terminate_on_posture: true
  posture_min_height: 0.55
  commands:
    range_fraction: 0.8
runner:
  num_envs: 512
  steps_per_env: 32
  workers: 2
  action_std: 0.05
  init_checkpoint: checkpoints/in_progress/moral_flat_9/checkpoints/model_000120.pt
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
