name: moral_plus_1ms_nocmd
env:
  variant: moral_plus
  robots: [a1, aliengo, anymal_b, anymal_c]
  terrain_kinds: [flat]
  terrain_weights: {}
  episode_length_s: 20.0
  rebuild_period_s: 20.0
  simulation:
    time_step: 0.001
    control_period: 0.01
    contact_model: point
    discrete_contact_approximation: lagged
    spawn_clearance: 0.002
    use_sampled_output_ports: false
    pd_in_plant: true
  commands:
    v_x_max: 1.0
    v_y_max: 0.75
    omega_z_max: 1.5
    range_fraction: 0.8
    zero_fraction: 0.1
    turn_fraction: 0.1
    resample_period: 4.0
    first_change_random: true
  joint_controller: plant_pd
  admission: true
  vectorized: true
  robots_per_plant: 2
  terminate_on_posture: false
  heightmap_noise: [0.02, 0.1]
  posture_min_height: 0.5
ppo:
  gamma: 0.997
  lam: 0.95
  num_learning_epochs: 4
  num_mini_batches: 4
  clip_param: 0.2
  value_loss_coef: 0.5
  entropy_coef: 0.0
  use_clipped_value_loss: true
  learning_rate: 0.0001
  schedule: adaptive
  desired_kl: 0.01
  min_learning_rate: 1.0e-05
  max_learning_rate: 0.01
  max_grad_norm: 1.0
  estimator_beta: 0.04
  estimator_training: separate
  estimator_learning_rate: 0.0005
  estimator_reads_command: false
  action_smoothness_coef: 0.0
  critic_warmup_learning_rate: 0.001
runner:
  num_envs: 512
  steps_per_env: 32
  iterations: 3000
  workers: 2
  backend: process
  ray_address: ''
  seed: 0
  checkpoint_every: 5
  keep_checkpoints: 3
  keep_models_every: 25
  action_std: 0.1
  learn_action_std: false
  action_noise_correlation: 0.0
  worker_timeout_s: 900.0
  max_worker_restarts: 20
  init_checkpoint: checkpoints/in_progress/moral_plus_1ms_desync/checkpoints/model_000696.pt
  init_widen_actor: false
  init_fresh_critic: false
  init_curricula: true
  critic_warmup_iterations: 20
  tensorboard: true
  progress: false
  mean_probe_every: 20
  keep_best: true
  mean_probe_envs: 48
  mean_probe_seconds: 4.0
rewards:
  lin_vel: 3.0
  ang_vel: 1.5
  orientation: -5.0
  height: -20.0
  undesired_motion: -0.5
  joint_position: -0.2
  joint_velocity: -0.0003
  joint_acceleration: -1.0e-07
  joint_torque: -3.5e-05
  action_smoothness: -0.12
  action_smoothness_2: -0.05
  foot_slip: -0.25
  air_time: 6.0
  foot_clearance: 0.0
  swing_height: 0.0
  foot_clearance_height: 0.25
  termination: -0.2
  scale_by_dt: true
  only_positive_rewards: false
  air_time_min_swing: 0.025
robot_curriculum:
  particle_filter:
    num_particles: 30
    walk_fraction: 0.1
    fresh_fraction: 0.4
    band: [0.45, 0.95]
    zero_weight: 1.0
    update_period_s: 20.0
    walk_reach: 1.5
    walk_jitter: 0.05
    falls_forfeit_episode: true
    skip_slow_commands: false
    nearest_when_none_in_band: false
    max_admission_tries: 10
  sampling:
    hip_position: 0.15
    link_length: 0.2
    base_mass: 0.3
    link_mass: 0.3
    base_com: 0.03
    pd_gain: 0.2
    torque_limit: 0.2
    foot_radius: 0.15
    nominal_hfe: 0.0
    nominal_kfe: 0.0
  reference_in_first_slot: true
terrain_curriculum:
  particle_filter:
    num_particles: 12
    walk_fraction: 0.4
    fresh_fraction: 0.1
    band: [0.45, 0.95]
    zero_weight: 0.0
    update_period_s: 20.0
    walk_reach: 1.5
    walk_jitter: 0.05
    falls_forfeit_episode: true
    skip_slow_commands: false
    nearest_when_none_in_band: false
    max_admission_tries: 10
  sampling_range:
    initial: 0.1
    step: 0.01
    minimum: 0.1
    maximum: 1.0
    high: 0.7
    low: 0.55
penalty_curriculum:
  initial_penalty_scale: 0.25
  exponent: 1.0
