# MorAL_blind on the paper's terrain mix (issue 8): from the shipped flat-ground controller
# (checkpoints/moral_blind/policy.pt, stage 7's iteration 442), the four terrain families at the
# paper's lottery (flat 10 %, slope / stairs / hilly 30 % each) under the adaptive terrain curriculum
# from SR 0.1, the full command ranges (stage 7 trained at 80 %). Blind: no heightmap, so the terrain
# reaches the policy only through proprioception and the estimator.
# The layout of moral_plus_terrain_2 (256 envs x 64 steps, the same 16 384 samples per iteration with
# half the worlds of 512 x 32), with the paper's 20 s world redraws: since the slope and hill worlds
# got cheap (2026-12-14: 3.8 and 32 MB, 0.05 and 0.4 s per world at SR 0.1, benchmarks/world_build.py)
# a redraw of a worker's 128 worlds takes seconds, not the 3 minutes that made stage 2 redraw every 40 s.
# Action std 0.15, k_c 0.25 and the optimiser settings as MorAL_blind's flat stages.
name: moral_blind_terrain
env:
  variant: moral_blind
  terrain_kinds: [flat, slope, stairs, hilly]
  commands:
    range_fraction: 1.0
runner:
  num_envs: 256
  steps_per_env: 64
  workers: 2
  action_std: 0.15
  init_checkpoint: checkpoints/moral_blind/policy.pt
  checkpoint_every: 5
  keep_checkpoints: 3
  iterations: 3000
  mean_probe_every: 40
rewards:
  only_positive_rewards: false
ppo:
  num_mini_batches: 4
  learning_rate: 1.0e-4
penalty_curriculum:
  initial_penalty_scale: 0.25
  exponent: 1.0
