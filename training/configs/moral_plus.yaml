# MorAL+: four reference robots, blind actor, critic with the noise-free heightmap H.
name: moral_plus
env:
  variant: moral_plus
