# Step response of the velocity tracking (docs/training.md, "The step response"):
# `ppal simulate --commands docs/schedules/step_response.yaml --json` reports each phase's mean
# velocity, so the 0.1 s phases after each step trace how fast the robot follows a new command:
# standing -> 0.6 m/s forward, then a reversal to -0.6 m/s (the evaluations' commands jump every 4 s).
phases:
  - {name: stand, seconds: 2.0, command: [0.0, 0.0, 0.0]}
  - {name: fwd_0.1s, seconds: 0.1, command: [0.6, 0.0, 0.0]}
  - {name: fwd_0.2s, seconds: 0.1, command: [0.6, 0.0, 0.0]}
  - {name: fwd_0.3s, seconds: 0.1, command: [0.6, 0.0, 0.0]}
  - {name: fwd_0.4s, seconds: 0.1, command: [0.6, 0.0, 0.0]}
  - {name: fwd_0.5s, seconds: 0.1, command: [0.6, 0.0, 0.0]}
  - {name: fwd_0.6s, seconds: 0.1, command: [0.6, 0.0, 0.0]}
  - {name: fwd_0.7s, seconds: 0.1, command: [0.6, 0.0, 0.0]}
  - {name: fwd_0.8s, seconds: 0.1, command: [0.6, 0.0, 0.0]}
  - {name: fwd_0.9s, seconds: 0.1, command: [0.6, 0.0, 0.0]}
  - {name: fwd_1.0s, seconds: 0.1, command: [0.6, 0.0, 0.0]}
  - {name: fwd_1.1s, seconds: 0.1, command: [0.6, 0.0, 0.0]}
  - {name: fwd_1.2s, seconds: 0.1, command: [0.6, 0.0, 0.0]}
  - {name: fwd_hold, seconds: 2.8, command: [0.6, 0.0, 0.0]}
  - {name: back_0.1s, seconds: 0.1, command: [-0.6, 0.0, 0.0]}
  - {name: back_0.2s, seconds: 0.1, command: [-0.6, 0.0, 0.0]}
  - {name: back_0.3s, seconds: 0.1, command: [-0.6, 0.0, 0.0]}
  - {name: back_0.4s, seconds: 0.1, command: [-0.6, 0.0, 0.0]}
  - {name: back_0.5s, seconds: 0.1, command: [-0.6, 0.0, 0.0]}
  - {name: back_0.6s, seconds: 0.1, command: [-0.6, 0.0, 0.0]}
  - {name: back_0.7s, seconds: 0.1, command: [-0.6, 0.0, 0.0]}
  - {name: back_0.8s, seconds: 0.1, command: [-0.6, 0.0, 0.0]}
  - {name: back_0.9s, seconds: 0.1, command: [-0.6, 0.0, 0.0]}
  - {name: back_1.0s, seconds: 0.1, command: [-0.6, 0.0, 0.0]}
  - {name: back_1.1s, seconds: 0.1, command: [-0.6, 0.0, 0.0]}
  - {name: back_1.2s, seconds: 0.1, command: [-0.6, 0.0, 0.0]}
  - {name: back_hold, seconds: 2.8, command: [-0.6, 0.0, 0.0]}
