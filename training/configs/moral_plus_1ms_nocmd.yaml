# MorAL+ whose estimator does not read the velocity command (issue 8; ours): moral_plus_1ms_desync's
# iteration 696 (committed in checkpoints/in_progress/moral_plus_1ms_desync/) continued under that stage's
# settings, curricula continued, with ppo.estimator_reads_command false: the estimator's first-layer
# weights on the 18 command entries of o^H are zeroed at the start and held at zero
# (training/controller_policy.py), so v* and o_m* come from the proprioception alone.
# Why: the desync stage's estimator leans on the command (dv*_x/dcmd_x about 0.6 on A1), and after a
# command jump its v* runs ahead of the robot (65 % of the jump after 0.05 s on A1 against v's 31 %;
# ANYmal C 51 % against 12 %), so the actor sees a fraction of the error it has to close; with the weights
# zeroed and the estimator refitted offline, the actor, trained on the leaning estimator, tracked no better
# (docs/training.md, "The estimator reads the command"), so the actor has to learn on the new v* here.
# The zeroed estimator starts off (v* RMSE about 0.3 m/s), so the first 20 iterations fit only the critic
# and the estimator (runner.critic_warmup_iterations), the estimator at 5e-4 instead of 1e-4.
# Result (2026-12-24, session 35): 151 iterations (2.47 M samples, 1.03 h), committed resumable in
# checkpoints/in_progress/moral_plus_1ms_nocmd/. It tracks worse than the shipped mean: means of its
# checkpoints score v_x RMSE A1 0.122-0.125, ANYmal C 0.141-0.145 over all samples on 20 probe segments
# (the shipped mean 0.116, 0.137), the settled offset grown (A1 0.075 against 0.064, ANYmal C 0.077 against
# 0.042), the step response unchanged; not continued.
name: moral_plus_1ms_nocmd
env:
  variant: moral_plus
  simulation:
    time_step: 0.001
  terrain_kinds: [flat]
  commands:
    range_fraction: 0.8
    turn_fraction: 0.1
    first_change_random: true
runner:
  num_envs: 512
  steps_per_env: 32
  workers: 2
  action_std: 0.1
  init_checkpoint: checkpoints/in_progress/moral_plus_1ms_desync/checkpoints/model_000696.pt
  init_curricula: true
  critic_warmup_iterations: 20
  checkpoint_every: 5
  keep_checkpoints: 3
  keep_models_every: 25
  iterations: 3000
  mean_probe_every: 20
rewards:
  only_positive_rewards: false
ppo:
  num_mini_batches: 4
  learning_rate: 1.0e-4
  estimator_learning_rate: 5.0e-4
  estimator_reads_command: false
penalty_curriculum:
  initial_penalty_scale: 0.25
  exponent: 1.0
