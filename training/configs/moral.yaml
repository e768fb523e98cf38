# MorAL (Luo et al.): a single reference robot (A1), blind actor, perceptive critic.
# Every field not given here takes the paper's default (training/config.py).
name: moral
env:
  variant: moral
  robots: [a1]
