# Stage 2 of the MorAL+ flat-ground controller (issue 8): continues the networks of stage 1
# (moral_plus_flat.yaml, 780 iterations, which learned to stand) with what stage 1 taught us:
# - the action std stays fixed at 0.25 (the paper's fixed std): learned, with the paper's entropy
#   coefficient 0, it shrank 0.4 % per iteration (0.250 -> 0.241 in 32 iterations), which would end
#   exploration within a few hundred;
# - a larger batch, 96 environments x 64 steps = 6 144 samples per iteration (stage 1: 3 072), so each
#   KL-limited step follows a less noisy gradient;
# - a starting learning rate of 1e-4: a fresh Adam at the default 1e-3 wrecks a trained policy in
#   its first update (KL 36 measured), the adaptive schedule takes it from there;
# - (code, not this file) the air-time term ignores contact flicker shorter than 0.025 s
#   (rewards.air_time_min_swing): under stage 1's policy 85 % of "swings" were 1-2 ticks, and their
#   touchdown penalties (-0.0035 per step on A1) outweighed a quarter of the tracking reward;
# - the per-step reward is not clipped at 0 (rewards.only_positive_rewards: false). Clipping was needed
#   while a young policy lost about 0.002 per step alive (the -0.2 penalty was repaid after ~100 steps,
#   dying early paid). Stage 1's policy nets about 0 per step unclipped (-0.002..+0.001 over the four
#   references), so falling is a pure loss again; and clipped, a quarter of its steps (large commands
#   it does not follow; sum about -0.006) were all-zero: no signal towards moving where moving matters
#   most.
name: moral_plus_flat_2
env:
  variant: moral_plus
  terrain_kinds: [flat]
runner:
  num_envs: 96
  steps_per_env: 64
  workers: 2
  action_std: 0.25
  init_checkpoint: checkpoints/in_progress/moral_plus_flat/checkpoints/model_000780.pt
  checkpoint_every: 10
  keep_checkpoints: 3
  iterations: 3000
rewards:
  only_positive_rewards: false
ppo:
  num_mini_batches: 4
  estimator_training: joint  # as it ran (before the 'separate' default, training/ppo.py)
  learning_rate: 1.0e-4
