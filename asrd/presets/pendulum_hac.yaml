# Original hyperparameters of HAC on pendulum (the *_trained parameter files of the original runs).
# buffer_size: null derives the original size from steps, budgets and the number of HER goals.
env: pendulum
algo: hac
steps: 300000
test_frequency: 5
n_test_episodes: 20
seed: 3295
top_budget: 27
child_failure_penalty: -27.0
delta_t_aux_weight: 0.0
low:
  gamma: 0.99
  alpha: 9.59335085594554e-05
  tau: 0.016975014722561594
  lr: 0.0017074162269884135
  hidden: [32, 32]
  batch_size: 256
  grad_steps_per_env_step: 1.0
  learning_starts: 0
  her_strategy: episode
  n_hindsight_goals: 3
  force_negative: true
  buffer_size: null
top:
  gamma: 0.99
  alpha: 0.371509078758707
  tau: 0.016975014722561594
  lr: 0.0017074162269884135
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
