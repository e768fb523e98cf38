# MorAL+ from the shipped MorAL (issue 8): does a stride learnt on A1 survive training on the four
# training references, or does the policy fall back into the vibration every four-robot controller
# walks with? Every MorAL+, MorAL_blind and PPAL we trained drives its joint targets at 13-21 Hz (99 %
# of their power above 8 Hz; the feet tap 8-20 times a second, 1 cm high), MorAL, the one trained on
# A1 alone, bounds at 3 Hz (docs/training.md, "What we learned"); redoing MorAL_blind's stage 4 on A1
# alone from its four-robot stage 3 vibrated too, so the gait is chosen before that. MorAL and MorAL+
# have the same networks (they differ only in their training robots), so the shipped MorAL
# (stage 10's iteration 159) starts this run as it is (training/warm_start.py:shares_networks).
# Settings: MorAL's stage 10 (80 % of the ranges) with the four references, action std 0.05 -> 0.1 for
# the new robots, k_c 0.54 -> 0.25 and no posture termination (the four-robot stages' values): at 0.54
# the MorAL policy's per-step reward on the four robots started at -0.084, so staying alive was worth
# less than the termination penalty, and with episodes ending below 0.55 of the nominal height (MorAL's
# stage 10) the rollouts fell 130 times per simulated minute at iteration 39, the probe's bigger robots
# 9 times in 4 s, while A1's share of the commanded speed fell from 0.75 to 0.39. Judge it by
# `foot_heights.joint_targets` and `swings` on docs/schedules/forward_walk.yaml, per robot.
name: moral_plus_from_moral
env:
  variant: moral_plus
  terrain_kinds: [flat]
  commands:
    range_fraction: 0.8
runner:
  num_envs: 512
  steps_per_env: 32
  workers: 2
  action_std: 0.1
  init_checkpoint: checkpoints/moral/policy.pt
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
