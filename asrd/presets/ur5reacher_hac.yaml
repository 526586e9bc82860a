# Original hyperparameters of HAC on ur5reacher (the *_trained parameter files of the original runs).
# buffer_size: null derives the original size from steps, budgets and the number of HER goals.
env: ur5reacher
algo: hac
steps: 500000
test_frequency: 20
n_test_episodes: 20
seed: 3859
top_budget: 24
child_failure_penalty: -24.0
delta_t_aux_weight: 0.0
low:
  gamma: 0.99
  alpha: 0.02821774746178576
  tau: 0.011987881761644309
  lr: 0.0043319430406916215
  hidden: [64, 64, 64]
  batch_size: 1024
  grad_steps_per_env_step: 0.07
  learning_starts: 0
  her_strategy: episode
  n_hindsight_goals: 3
  force_negative: true
  buffer_size: null
top:
  gamma: 0.97
  alpha: 0.48800018649336224
  tau: 0.011987881761644309
  lr: 0.0043319430406916215
  hidden: [64, 64, 64]
  batch_size: 1024
  grad_steps_per_env_step: 0.07
  learning_starts: 0
  her_strategy: episode
  n_hindsight_goals: 3
  force_negative: true
  buffer_size: null
testing_fraction: 0.3
fully_random_fraction: 0.05
