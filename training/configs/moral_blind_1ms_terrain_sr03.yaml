# MorAL_blind on the paper's terrain mix at 1 ms, harder worlds (issue 8): the critic ablation of
# moral_plus_1ms_terrain_sr03. Everything is that stage's (the same start, moral_plus_1ms_terrain's
# iteration 242, terrain SR held at 0.3 or above, seed) but the critic: MorAL_blind's reads no height
# scan H, so it starts fresh (runner.init_fresh_critic) and the first 20 iterations fit only it
# (runner.critic_warmup_iterations), as in moral_blind_1ms_terrain. The two stages then differ only in
# what the critic sees, the comparison the paper's MorAL_blind / MorAL+ pair is about.
name: moral_blind_1ms_terrain_sr03
env:
  variant: moral_blind
  simulation:
    time_step: 0.001
  terrain_kinds: [flat, slope, stairs, hilly]
  rebuild_period_s: 40.0
  commands:
    range_fraction: 0.8
    turn_fraction: 0.1
terrain_curriculum:
  sampling_range:
    initial: 0.3
    minimum: 0.3
runner:
  num_envs: 256
  steps_per_env: 64
  workers: 2
  action_std: 0.1
  init_checkpoint: checkpoints/in_progress/moral_plus_1ms_terrain/checkpoints/model_000242.pt
  init_fresh_critic: true
  critic_warmup_iterations: 20
  checkpoint_every: 5
  keep_checkpoints: 3
  iterations: 3000
  mean_probe_every: 40
rewards:
  only_positive_rewards: false
ppo:
  num_mini_batches: 4
  learning_rate: 1.0e-4
penalty_curriculum:
  initial_penalty_scale: 0.25
  exponent: 1.0
