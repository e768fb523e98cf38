# MorAL (Luo et al.): a single reference robot (A1), blind actor, perceptive critic.
# Every field not given here takes the paper's default (training/config.py).
name: moral
env:
  variant: moral
  robots: [a1]
  simulation:
    # 1 ms, not SimulationConfig's 5 ms: gaits learned at 5 ms can depend on that step's contact
    # numerics and stop walking at finer steps (MorAL+ and PPAL did; docs/training.md), while the
    # MorAL+ trained at 1 ms (checkpoints/moral_plus) walks the same at 0.5 ms. Costs 1.9x the samples/s.
    time_step: 0.001
