# Stage 5 of the MorAL+ flat-ground controller (issue 8): stage 3's networks (iteration 339) again, with
# stage 4's base/thigh collision filter and action std 0.4, and falls forfeiting the rest of their
# episode in the curricula's tracking scores (ParticleFilterConfig.falls_forfeit_episode, on by default
# from now on).
# Why: in stage 4 the robot filter bred configurations the policy falls on within 0.3 s (their Tr_zero,
# counted over the 0.3 s they lived, fell inside the band; robots it stands on for 20 s score 1.0,
# above it), and from iteration ~90 most episodes lasted about 1 s (checkpoints/in_progress/
# moral_plus_flat_4/README.md). Stage 4's networks came out of that worse: started from them with the
# fixed scores on fresh configurations, 45 iterations averaged 0.3-0.6 s episodes, so this stage goes
# back to stage 3's. Everything else is stage 4's (96 x 64 samples per iteration, starting learning
# rate 1e-4) except the penalty curriculum:
# k_c starts at 0.25 and grows slowly (exponent 0.999: 0.43 after 500 iterations). Why: with std 0.4
# the exploration noise itself costs (action smoothness, joint acceleration, foot slip); per step the
# tracking terms earned 0.013 and the penalties cost 0.028 x k_c, so from k_c 0.47 on every step alive
# was a loss and falling (-0.2 once) paid: a first try at k_c 0.6 had 80-90 % of episodes end in a
# fall within 50 iterations. At 0.25 a step alive nets about +0.006.
name: moral_plus_flat_5
env:
  variant: moral_plus
  terrain_kinds: [flat]
runner:
  num_envs: 96
  steps_per_env: 64
  workers: 2
  action_std: 0.4
  init_checkpoint: checkpoints/in_progress/moral_plus_flat_3/checkpoints/model_000339.pt
  checkpoint_every: 10
  keep_checkpoints: 3
  iterations: 3000
rewards:
  only_positive_rewards: false
ppo:
  num_mini_batches: 4
  estimator_training: joint  # as it ran (before the 'separate' default, training/ppo.py)
  learning_rate: 1.0e-4
penalty_curriculum:
  initial_penalty_scale: 0.25
  exponent: 0.999
