# PPAL on the paper's terrain mix (issue 8), warm-started from MorAL+'s terrain stage 2 (iteration 362).
# PPAL is MorAL+ with the noisy heightmap Hn in the actor's input; the estimator and the critic (which
# reads the noise-free H) are the same networks. runner.init_widen_actor gives MorAL+'s actor the 108 Hn
# inputs with zero weights, so the run starts from exactly MorAL+'s controller and PPO learns to use the
# scan from there (training/warm_start.py); the Hn normaliser starts from the critic's H statistics.
# Why not from scratch: on these 2 cores PPAL from scratch would cost the 30+ M samples MorAL+ took to
# walk on flat ground before any terrain learning. The other settings are MorAL+ terrain stage 2's, with
# the paper's 20 s world redraws (the worlds are cheap to build now, docs/training.md "On terrain").
name: ppal_terrain
env:
  variant: ppal
  terrain_kinds: [flat, slope, stairs, hilly]
  rebuild_period_s: 20.0
  commands:
    range_fraction: 1.0
runner:
  num_envs: 256
  steps_per_env: 64
  workers: 2
  action_std: 0.15
  init_checkpoint: checkpoints/in_progress/moral_plus_terrain_2/checkpoints/model_000362.pt
  init_widen_actor: true
  checkpoint_every: 5
  keep_checkpoints: 3
  iterations: 3000
  mean_probe_every: 40
rewards:
  only_positive_rewards: false
ppo:
  num_mini_batches: 4
  learning_rate: 1.0e-4
  estimator_training: separate
  estimator_learning_rate: 1.0e-3
penalty_curriculum:
  initial_penalty_scale: 0.25
  exponent: 1.0
