# MorAL+ at 1 ms on flat ground with a wider stand-pose range (issue 8; ours): moral_plus_1ms_pose from its
# iteration 195 with one change, the thighs' shift U(-0.5, 0.5) rad instead of U(-0.35, 0.35) (knees as
# before, +-0.2). Why: at 195 the unseen Laikago (thighs at 0.67 rad front and hind) still falls in 15-17 of
# 20 segments, and its pose sits at the edge of the sampled ones: one of the 60 A1 and Aliengo robot
# particles held both thigh pairs within 0.1 rad of it (A1's hind thighs, 1.0 rad, reach 0.67 only at the
# range's end; Aliengo's, 1.2, never). Fresh robot curricula (no init_curricula), so every slot but the
# references' is drawn from the wider range at once. As for the first stage, the range was chosen knowing
# Laikago's pose: a Laikago result is zero-shot in the data, not in the choice of the range.
# Outcome: its iteration 180 ships as checkpoints/moral_plus_pose/ (Laikago SR* 0.34 at 80 % of the ranges, the
# default MorAL+ 0.00); the stage README has the probes.
name: moral_plus_1ms_pose_wide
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
    nominal_hfe: 0.5
    nominal_kfe: 0.2
runner:
  num_envs: 512
  steps_per_env: 32
  workers: 2
  action_std: 0.1
  init_checkpoint: checkpoints/in_progress/moral_plus_1ms_pose/checkpoints/model_000195.pt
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
