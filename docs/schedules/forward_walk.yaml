# Foot heights of a steady forward walk (docs/training.md, "What we learned": our controllers shuffle):
# `ppal simulate --commands docs/schedules/forward_walk.yaml --json` reports, in `foot_heights`, each
# leg's median, 90th percentile and highest foot height per phase, and in `swings` how often and how
# long each foot leaves the ground and how high; read the `walk` phase, after the 2 s the robots need
# to settle into the gait.
phases:
  - {name: stand, seconds: 1.0, command: [0.0, 0.0, 0.0]}
  - {name: start, seconds: 2.0, command: [0.6, 0.0, 0.0]}
  - {name: walk, seconds: 4.0, command: [0.6, 0.0, 0.0]}
