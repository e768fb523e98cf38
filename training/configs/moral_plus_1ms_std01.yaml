# MorAL+ at a 1 ms physics step, action std 0.1 (issue 8): moral_plus_1ms_turn.yaml from its
# iteration 94 with the exploration noise halved (runner.action_std 0.2 -> 0.1), everything else
# the same (10 % turns in place, 80 % of the command ranges, flat ground, four references).
# Why: at 94 sampled A1s turn in place at 1.02 of the command under std 0.2 but the policy mean at
# 0.47 (0.83 under std 0.1), and the nominal A1 at 0.34 rad/s under the demo's 1 rad/s: the noise
# still does part of the turning. The previous halving (0.4 -> 0.2, moral_plus_1ms_std02) moved the
# mean toward what the noise had done (Aliengo's mean 0.06-0.12 -> 0.25-0.39 of the command).
name: moral_plus_1ms_std01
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
  action_std: 0.1
  init_checkpoint: checkpoints/in_progress/moral_plus_1ms_turn/checkpoints/model_000094.pt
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
