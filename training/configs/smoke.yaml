# A couple of iterations in well under a minute on two cores: the pipeline end to end, nothing learned.
# MorAL+ on A1 and ANYmal C, flat ground and stairs, 8 environments x 24 steps over 2 workers,
# curricula small and updated every 0.24 s of rollout so their update path runs too.
name: smoke
env:
  variant: moral_plus
  robots: [a1, anymal_c]
  terrain_kinds: [flat, stairs]
  episode_length_s: 1.0
  rebuild_period_s: 0.5
  admission: false
runner:
  num_envs: 8
  steps_per_env: 24
  iterations: 2
  workers: 2
  checkpoint_every: 1
  keep_checkpoints: 3
  action_std: 0.5
  progress: false
ppo:
  num_mini_batches: 2
  num_learning_epochs: 2
robot_curriculum:
  particle_filter:
    num_particles: 3
    update_period_s: 0.24
terrain_curriculum:
  particle_filter:
    num_particles: 2
    update_period_s: 0.24
