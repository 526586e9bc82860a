# Original hyperparameters of HAC on platforms (the *_trained parameter files of the original runs).
# buffer_size: null derives the original size from steps, budgets and the number of HER goals.
env: platforms
algo: hac
steps: 5000000
test_frequency: 40
n_test_episodes: 10
seed: 466993
top_budget: 10
child_failure_penalty: -10.0
delta_t_aux_weight: 0.0
low:
  gamma: 0.99
  alpha: 0.004602373275383293
  tau: 0.012440788006519104
  lr: 0.0001435968522121922
  hidden: [32, 32]
  batch_size: 1024
  grad_steps_per_env_step: 0.5
  learning_starts: 20000
  her_strategy: future
  n_hindsight_goals: 3
  force_negative: true
  buffer_size: null
top:
  gamma: 0.97
  alpha: 1.6896109125055188
  tau: 0.012440788006519104
  lr: 0.0001435968522121922
  hidden: [32, 32]
  batch_size: 1024
  grad_steps_per_env_step: 0.5
  learning_starts: 20000
  her_strategy: future
  n_hindsight_goals: 3
  force_negative: true
  buffer_size: null
testing_fraction: 0.3
fully_random_fraction: 0.05
