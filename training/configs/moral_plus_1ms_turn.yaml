# MorAL+ at a 1 ms physics step with turns in place (issue 8): moral_plus_1ms_std02.yaml from its
# iteration 125 with 10 % of the training commands a turn in place (env.commands.turn_fraction 0.1:
# the linear command zero, the yaw rate uniform over its range), everything else the same.
# Why: at 125 the policy mean tracks the probes' yaw rate on A1 (0.97-0.99 of the command at 100-120)
# while it walks, but turns the nominal A1 at 0.09-0.18 rad/s under the demo's 1 rad/s turn in place
# (iterations 100-125; 0.26 at 50, 0.62 at 60, 0.30 at the parent's 285), and its 20-segment 1 ms
# evaluation on A1 fails 4 segments, each on the yaw rate. Uniform commands make turns in place rare
# (a planar speed under 0.1 m/s in about 2 % of them at 80 % of the ranges). legged_gym gets them by
# zeroing linear commands under 0.2 m/s (about 6.5 % here); a fraction of its own is the direct knob.
name: moral_plus_1ms_turn
env:
  variant: moral_plus
  simulation:
    time_step: 0.001
  terrain_kinds: [flat]
  commands:
    range_fraction: 0.8
    turn_fraction: 0.1
runner:
  num_envs: 512
  steps_per_env: 32
  workers: 2
  action_std: 0.2
  init_checkpoint: checkpoints/in_progress/moral_plus_1ms_std02/checkpoints/model_000125.pt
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
