# MorAL+ from MorAL at a 1 ms physics step (issue 8): std04 (moral_plus_from_moral_std04.yaml, from
# moral_plus_from_moral's iteration 485, action std 0.4, k_c 0.25, unclipped reward, 80 % of the ranges)
# with env.simulation.time_step 0.001 instead of the default 0.005 (Drake's own default plant step).
# Why: the vibration every four-robot controller walks with is an artefact of the 5 ms step. On
# docs/schedules/forward_walk.yaml (0.6 m/s) the shipped MorAL+ moves ANYmal C at 0.80 m/s with a 5 ms
# step, 0.46 at 2.5 ms, 0.40 at 2 ms and 0.00 at 1.25 and 1 ms (A1: 0.65, 0.24, 0.21, 0.08, 0.00; PPAL
# likewise), while MorAL's 3 Hz stride moves A1 at 0.54-0.56 at every step size
# (benchmarks/time_step_convergence.py, docs/training.md). With the lagged contact approximation's
# friction bound taken from the previous step's normal force, 20 ms foot taps get traction a real
# foot would not. At 1 ms that gait does not move the robot, so what the heavy robots learn to walk
# with here has to be a gait that also walks in the converged physics. The price: ten physics steps
# per control step instead of two, measured 790 samples/s against 1 450 at 5 ms (the networks and
# the Python around the plant cost the same at either step).
name: moral_plus_from_moral_1ms
env:
  variant: moral_plus
  simulation:
    time_step: 0.001
  terrain_kinds: [flat]
  commands:
    range_fraction: 0.8
runner:
  num_envs: 512
  steps_per_env: 32
  workers: 2
  action_std: 0.4
  init_checkpoint: checkpoints/in_progress/moral_plus_from_moral/checkpoints/model_000485.pt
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
