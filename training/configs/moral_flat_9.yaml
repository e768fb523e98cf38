# MorAL, stage 9 (issue 8): from stage 8's last iteration (184), the action std halved, 0.1 -> 0.05;
# everything else as stage 8 (posture termination on, k_c 0.54, A1 only, 80 % of the ranges).
# Why: under stage 8's posture termination the noisy rollouts fell less and less (3.2 -> 0.55 falls per
# simulated minute over 184 iterations) while the policy mean, which the evaluations run, did not
# (0.10-0.17 falls per probe environment in 4 s from iteration 80 on, about 2 per minute): the noise
# breaks up the mean's bounding cycle, so training under it sees too few of the falls the mean makes.
name: moral_flat_9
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
  action_std: 0.05
  init_checkpoint: checkpoints/in_progress/moral_flat_8/checkpoints/model_000184.pt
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
