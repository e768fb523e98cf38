# MorAL_blind, stage 2 (issue 8): from stage 1, which learned to stand in 136 iterations (1-5 of 512
# episodes end per iteration, none by falling in most), on to walking with what moved MorAL+ from
# standing to walking (its stages 2, 5-7, docs/training.md): the per-step reward no longer clipped at
# zero (clipping zeroes the reward in the steps with large commands, where moving matters most), action
# std 0.4 for exploration of a gait, start lr 1e-4 (a fresh Adam at 1e-3 jumps a trained policy).
name: moral_blind_flat_2
env:
  variant: moral_blind
  terrain_kinds: [flat]
  commands:
    range_fraction: 0.4
runner:
  num_envs: 512
  steps_per_env: 32
  workers: 2
  action_std: 0.4
  init_checkpoint: checkpoints/in_progress/moral_blind_flat/checkpoints/model_000136.pt
  checkpoint_every: 5
  keep_checkpoints: 3
  iterations: 3000
rewards:
  only_positive_rewards: false
ppo:
  num_mini_batches: 4
  learning_rate: 1.0e-4
penalty_curriculum:
  initial_penalty_scale: 0.25
  exponent: 1.0
