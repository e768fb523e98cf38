# MorAL_blind: four reference robots, blind actor and blind critic.
name: moral_blind
env:
  variant: moral_blind
  simulation:
    # 1 ms, not SimulationConfig's 5 ms: gaits learned at 5 ms can depend on that step's contact
    # numerics and stop walking at finer steps (MorAL+ and PPAL did; docs/training.md), while the
    # MorAL+ trained at 1 ms (checkpoints/moral_plus) walks the same at 0.5 ms. Costs 1.9x the samples/s.
    time_step: 0.001
