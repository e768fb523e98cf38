# PPAL: four reference robots, the actor reads the noisy heightmap Hn, the critic H.
name: ppal
env:
  variant: ppal
