# MorAL+ at a 1 ms physics step, action std 0.2 (issue 8): moral_plus_from_moral_1ms.yaml from its
# iteration 285 with the exploration noise halved (0.4 -> 0.2), everything else the same.
# Why: at 285 the policy mean walks A1, ANYmal B and C (probe: 0.92 / 0.78 / 1.07 of the commanded
# planar speed at 260) but stands on Aliengo (0.06-0.12 from iteration 200 to 280) while the noisy
# rollouts move Aliengo at 0.7-0.8: the noise does Aliengo's walking. Rolled out on sampled Aliengos
# at std 0 / 0.1 / 0.2 / 0.4 the same networks move at 0.19 / 0.34 / 0.58 / 0.71 of the command. A
# Gaussian of std s makes PPO climb the return smoothed over +-s of the mean; at 0.2 the rollouts still
# walk Aliengo, so there is a gradient, but the smoothed objective is nearer the mean's own. The paper
# keeps the std fixed; lowering it between stages is the fixed-std analogue of the learned std that
# rsl_rl's runs shrink.
name: moral_plus_1ms_std02
env:
  variant: moral_plus
  simulation:
    time_step: 0.001
  terrain_kinds: [flat]
  commands:
    range_fraction: 0.8
runner:
  num_envs: 512
  steps_per_env: 32
  workers: 2
  action_std: 0.2
  init_checkpoint: checkpoints/in_progress/moral_plus_from_moral_1ms/checkpoints/model_000285.pt
  checkpoint_every: 5
  keep_checkpoints: 3
  iterations: 3000
  mean_probe_every: 20
rewards:
  only_positive_rewards: false
ppo:
  num_mini_batches: 4
  learning_rate: 1.0e-4
penalty_curriculum:
  initial_penalty_scale: 0.25
  exponent: 1.0
