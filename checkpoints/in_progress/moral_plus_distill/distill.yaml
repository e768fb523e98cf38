rounds: 6
num_envs: 128
steps_per_env: 250
epochs: 15
mini_batch_size: 2048
learning_rate: 0.001
seed: 0
