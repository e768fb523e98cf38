# MorAL_blind on the paper's terrain mix at a 1 ms physics step (issue 8): the critic ablation of
# moral_plus_1ms_terrain. Everything is that stage's (the same start, terrain lottery and curriculum,
# 1 ms, std 0.1, 256 envs x 64 steps, worlds redrawn every 40 s, seed) but the critic: MorAL_blind's
# reads no height scan H. The actor and estimator start as the shipped 1 ms MorAL+'s
# (moral_plus_1ms_std01's 161: the same blind actor input), the critic fresh (runner.init_fresh_critic;
# MorAL+'s critic reads H, so it cannot be carried over), and the first 20 iterations fit only the
# critic (runner.critic_warmup_iterations, at ppo.critic_warmup_learning_rate 1e-3) so its first,
# arbitrary advantages do not steer the walking actor. The two stages then differ only in what the
# critic sees, which is what the paper's MorAL_blind / MorAL+ comparison isolates.
name: moral_blind_1ms_terrain
env:
  variant: moral_blind
  simulation:
    time_step: 0.001
  terrain_kinds: [flat, slope, stairs, hilly]
  rebuild_period_s: 40.0
  commands:
    range_fraction: 0.8
    turn_fraction: 0.1
runner:
  num_envs: 256
  steps_per_env: 64
  workers: 2
  action_std: 0.1
  init_checkpoint: checkpoints/in_progress/moral_plus_1ms_std01/checkpoints/model_000161.pt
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
