# Lateral gait (docs/training.md, "Why the unseen Laikago falls": most of its falls come under |v_y| of
# 0.3-0.6 m/s): `ppal simulate --robot laikago --commands docs/schedules/lateral_walk.yaml --json` reports
# each phase's mean velocity, `swings` per leg and whether and when it fell; read `left` and `right`, after
# the 1 s a robot needs to settle into a sideways gait.
phases:
  - {name: stand, seconds: 1.0, command: [0.0, 0.0, 0.0]}
  - {name: left_start, seconds: 1.0, command: [0.0, 0.5, 0.0]}
  - {name: left, seconds: 3.0, command: [0.0, 0.5, 0.0]}
  - {name: right_start, seconds: 1.0, command: [0.0, -0.5, 0.0]}
  - {name: right, seconds: 3.0, command: [0.0, -0.5, 0.0]}
