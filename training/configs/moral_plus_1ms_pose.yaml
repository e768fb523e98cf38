# MorAL+ at 1 ms on flat ground with randomised stand poses (issue 8; ours, not the paper's): the
# shipped 1 ms MorAL+ (moral_plus_1ms_std01's 161) with everything of its stage (std 0.1, 80 % of the
# ranges, 10 % turns in place, four references) and every sampled robot's stand-pose thighs shifted
# by U(-0.35, 0.35) rad and knees by U(-0.2, 0.2) rad, front and hind pairs independently
# (robot_curriculum.sampling.nominal_hfe / nominal_kfe; the reference robots themselves keep their
# poses in slot 0). Why: the unseen Laikago falls because it stands with its hind thighs at 0.67 rad
# where the training robots hold 1.0-1.2 (docs/training.md, "Why the unseen Laikago falls"). The
# ranges were chosen knowing Laikago's pose (A1's and Aliengo's ranges reach it), so a Laikago
# result of this stage is zero-shot in its data, not in the choice of the ranges.
name: moral_plus_1ms_pose
env:
  variant: moral_plus
  simulation:
    time_step: 0.001
  terrain_kinds: [flat]
  commands:
    range_fraction: 0.8
    turn_fraction: 0.1
robot_curriculum:
  sampling:
    nominal_hfe: 0.35
    nominal_kfe: 0.2
runner:
  num_envs: 512
  steps_per_env: 32
  workers: 2
  action_std: 0.1
  init_checkpoint: checkpoints/in_progress/moral_plus_1ms_std01/checkpoints/model_000161.pt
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
