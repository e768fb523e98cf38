# MorAL, stage 2 (issue 8): from stage 1's iteration 103 (A1 stands: 0-2 of 512 episodes end per
# iteration), MorAL_blind's stage 2 recipe (moral_blind_flat_2.yaml): the per-step reward no longer
# clipped at 0, action std 0.4 (in both earlier lineages the first steps appeared only under this much
# noise; at 0.25 MorAL+ stages 2-3 did not step), learning rate 1e-4, 40 % of the command ranges, k_c
# held at 0.25. The policy mean is probed every 20 iterations: under std 0.4 the noisy rollouts step
# long before the mean does (MorAL_blind: 0.44 against 0.03), and the next stage lowers the std.
name: moral_flat_2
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
  action_std: 0.4
  init_checkpoint: checkpoints/in_progress/moral_flat/checkpoints/model_000103.pt
  checkpoint_every: 5
  keep_checkpoints: 3
  iterations: 3000
  mean_probe_every: 20
rewards:
  only_positive_rewards: false
ppo:
  num_mini_batches: 4
  learning_rate: 1.0e-4
penalty_curriculum:
  initial_penalty_scale: 0.25
  exponent: 1.0
