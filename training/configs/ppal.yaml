# PPAL: four reference robots, the actor reads the noisy heightmap Hn, the critic H.
name: ppal
env:
  variant: ppal
  simulation:
    # 1 ms, not SimulationConfig's 5 ms: gaits learned at 5 ms can depend on that step's contact
    # numerics and stop walking at finer steps (MorAL+ and PPAL did; docs/training.md), while the
    # MorAL+ trained at 1 ms (checkpoints/moral_plus) walks the same at 0.5 ms. Costs 1.9x the samples/s.
    time_step: 0.001
