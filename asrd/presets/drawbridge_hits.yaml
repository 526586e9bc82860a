# Original hyperparameters of HITS on drawbridge (the *_trained parameter files of the original runs).
# buffer_size: null derives the original size from steps, budgets and the number of HER goals.
env: drawbridge
algo: hits
steps: 800000
test_frequency: 10
n_test_episodes: 10
seed: 434866
top_budget: 5
child_failure_penalty: -5.0
delta_t_aux_weight: 2.2554846119988454
low:
  gamma: 0.99
  alpha: 0.05413320369694484
  tau: 0.3143822236379807
  lr: 7.227658105394519e-05
  hidden: [32, 32]
  batch_size: 256
  grad_steps_per_env_step: 1.0
  learning_starts: 0
  her_strategy: future
  n_hindsight_goals: 3
  force_negative: false
  buffer_size: null
top:
  gamma: 0.97
  alpha: 0.020709754482693517
  tau: 0.3143822236379807
  lr: 7.227658105394519e-05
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
