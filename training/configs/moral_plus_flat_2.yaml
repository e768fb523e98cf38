# Stage 2 of the MorAL+ flat-ground controller (issue 8): continues the networks of stage 1
# (moral_plus_flat.yaml, 780 iterations, which learned to stand) with what stage 1 taught us:
# - a learned action std (stage 1's fixed 0.25 left the KL-adaptive learning rate at 1e-5..1e-4);
# - a larger batch, 96 environments x 64 steps = 6 144 samples per iteration (stage 1: 3 072), so each
#   KL-limited step follows a less noisy gradient;
# - a starting learning rate of 1e-4: a fresh Adam at the default 1e-3 wrecks a trained policy in
#   its first update (KL 36 measured), the adaptive schedule takes it from there;
# - (code, not this file) the air-time term ignores contact flicker shorter than 0.025 s
#   (rewards.air_time_min_swing): under stage 1's policy 85 % of "swings" were 1-2 ticks, and their
#   touchdown penalties (-0.0035 per step on A1) outweighed a quarter of the tracking reward.
# - the per-step reward is not clipped at 0 (rewards.only_positive_rewards: false). Clipping was needed
#   while a young policy lost reward every step alive (dying early paid); stage 1's policy earns about
#   +0.02 per step on average, but in a quarter of its steps (large commands it does not follow) the
#   sum is about -0.006 and clipping made those steps all-zero: no signal towards moving where moving
#   matters most.
name: moral_plus_flat_2
env:
  variant: moral_plus
  terrain_kinds: [flat]
runner:
  num_envs: 96
  steps_per_env: 64
  workers: 2
  action_std: 0.25
  learn_action_std: true
  init_checkpoint: checkpoints/in_progress/moral_plus_flat/checkpoints/model_000780.pt
  checkpoint_every: 10
  keep_checkpoints: 3
  iterations: 3000
rewards:
  only_positive_rewards: false
ppo:
  num_mini_batches: 4
  learning_rate: 1.0e-4
