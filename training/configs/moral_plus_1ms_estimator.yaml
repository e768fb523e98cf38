# MorAL+ estimator fine-tune (issue 8; ours): the shipped MorAL+ (moral_plus_1ms_std01's 161, the default
# checkpoints/moral_plus/) with its actor frozen (runner.critic_warmup_iterations over the whole run: only the
# critic and the estimator move) and the estimator's Adam at 1e-3 instead of 1e-4; its robot curricula
# continued (runner.init_curricula). Everything else is moral_plus_1ms_std01's.
# Why: the settled v_x error is mostly a constant offset per command (A1 0.073 of 0.093 at 80 %), and that
# offset is the estimator's: over 40 settled command intervals of A1 (the success_80 segments 0-7) the
# per-interval mean tracking error cmd - v correlates 0.86 with the estimate's mean error v* - v (0.82 in
# v_y), and the two differ by 0.032 m/s RMS against an offset of 0.068: the actor drives its estimate to
# the command. The estimator's training RMSE sat at 0.09-0.10 m/s in v_x for the 161 iterations of
# moral_plus_1ms_std01 at 1e-4.
# Result (2026-12-24, 79 iterations): worse in evaluation (A1 e_x 0.093 -> 0.095-0.119 on 20 probe segments),
# the estimator following the phase of the environments' synchronised command changes at 1e-3; not committed
# (docs/training.md, "Where the offset comes from").
name: moral_plus_1ms_estimator
env:
  variant: moral_plus
  simulation:
    time_step: 0.001
  terrain_kinds: [flat]
  commands:
    range_fraction: 0.8
    turn_fraction: 0.1
runner:
  num_envs: 512
  steps_per_env: 32
  workers: 2
  action_std: 0.1
  init_checkpoint: checkpoints/in_progress/moral_plus_1ms_std01/checkpoints/model_000161.pt
  init_curricula: true
  critic_warmup_iterations: 3000
  checkpoint_every: 5
  keep_checkpoints: 3
  iterations: 3000
  mean_probe_every: 20
rewards:
  only_positive_rewards: false
ppo:
  num_mini_batches: 4
  learning_rate: 1.0e-4
  estimator_learning_rate: 1.0e-3
penalty_curriculum:
  initial_penalty_scale: 0.25
  exponent: 1.0
