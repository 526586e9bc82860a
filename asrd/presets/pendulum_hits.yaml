# Original hyperparameters of HITS on pendulum (the *_trained parameter files of the original runs).
# buffer_size: null derives the original size from steps, budgets and the number of HER goals.
env: pendulum
algo: hits
steps: 300000
test_frequency: 5
n_test_episodes: 20
seed: 3295
top_budget: 22
child_failure_penalty: -22.0
delta_t_aux_weight: 3.6479097082879735
low:
  gamma: 0.99
  alpha: [-2.60162130869488, 0.0, 0.006441137873509102]
  tau: 0.01258608875021
  lr: 0.006441137873509102
  hidden: [32, 32]
  batch_size: 256
  grad_steps_per_env_step: 1.0
  learning_starts: 0
  her_strategy: future
  n_hindsight_goals: 6
  force_negative: false
  buffer_size: null
top:
  gamma: 0.99
  alpha: 2.525263906546272
  tau: 0.01258608875021
  lr: 0.006441137873509102
  hidden: [32, 32]
  batch_size: 256
  grad_steps_per_env_step: 1.0
  learning_starts: 0
  her_strategy: future
  n_hindsight_goals: 3
  force_negative: true
  buffer_size: null
testing_fraction: 0.3
fully_random_fraction: 0.05
