# MorAL_blind: four reference robots, blind actor and blind critic.
name: moral_blind
env:
  variant: moral_blind
