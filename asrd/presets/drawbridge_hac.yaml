# Original hyperparameters of HAC on drawbridge (the *_trained parameter files of the original runs).
# buffer_size: null derives the original size from steps, budgets and the number of HER goals.
env: drawbridge
algo: hac
steps: 500000
test_frequency: 10
n_test_episodes: 10
seed: 434866
top_budget: 5
child_failure_penalty: -5.0
delta_t_aux_weight: 0.0
low:
  gamma: 0.99
  alpha: 0.0010090475713801178
  tau: 0.2030684125734452
  lr: 0.00021467663668346432
  hidden: [32, 32]
  batch_size: 1024
  grad_steps_per_env_step: 0.07
  learning_starts: 0
  her_strategy: future
  n_hindsight_goals: 4
  force_negative: true
  buffer_size: null
top:
  gamma: 0.97
  alpha: [-0.045676907152379265, 0.0, 0.001]
  tau: 0.2030684125734452
  lr: 0.00021467663668346432
  hidden: [32, 32]
  batch_size: 1024
  grad_steps_per_env_step: 0.07
  learning_starts: 0
  her_strategy: future
  n_hindsight_goals: 3
  force_negative: true
  buffer_size: null
testing_fraction: 0.3
fully_random_fraction: 0.05
