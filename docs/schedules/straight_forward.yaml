# Straight ahead, faster by steps (docs/training.md, "MorAL": a bound at speed).
# `ppal simulate --variant moral --commands docs/schedules/straight_forward.yaml --json`: each phase's
# mean velocity, and `min_base_height` (the lowest base height of the run; the fall line is half the
# nominal height, 0.149 m on A1). Phases of 3 s at 0.5, 0.6, 0.7 and 0.8 m/s after 1 s of standing.
phases:
  - {name: stand, seconds: 1.0, command: [0.0, 0.0, 0.0]}
  - {name: fwd_0.5, seconds: 3.0, command: [0.5, 0.0, 0.0]}
  - {name: fwd_0.6, seconds: 3.0, command: [0.6, 0.0, 0.0]}
  - {name: fwd_0.7, seconds: 3.0, command: [0.7, 0.0, 0.0]}
  - {name: fwd_0.8, seconds: 3.0, command: [0.8, 0.0, 0.0]}
