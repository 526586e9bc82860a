# Original hyperparameters of HITS on platforms (the *_trained parameter files of the original runs).
# buffer_size: null derives the original size from steps, budgets and the number of HER goals.
env: platforms
algo: hits
steps: 5000000
test_frequency: 40
n_test_episodes: 20
seed: 526111
top_budget: 10
child_failure_penalty: -10.0
delta_t_aux_weight: 0.05323384864151526
low:
  gamma: 0.99
  alpha: 0.004189083521541997
  tau: 0.021421017364015173
  lr: 0.0001940204674106782
  hidden: [32, 32]
  batch_size: 512
  grad_steps_per_env_step: 0.5
  learning_starts: 20000
  her_strategy: future
  n_hindsight_goals: 3
  force_negative: false
  buffer_size: null
top:
  gamma: 0.97
  alpha: 1.1172711243974338
  tau: 0.021421017364015173
  lr: 0.0001940204674106782
  hidden: [32, 32]
  batch_size: 512
  grad_steps_per_env_step: 0.5
  learning_starts: 20000
  her_strategy: future
  n_hindsight_goals: 3
  force_negative: true
  buffer_size: null
testing_fraction: 0.3
fully_random_fraction: 0.05
