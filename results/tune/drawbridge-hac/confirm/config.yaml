env: drawbridge
algo: hac
steps: 500000
test_frequency: 10
n_test_episodes: 10
seed: 434866
top_budget: 5
child_failure_penalty: -5.0
delta_t_aux_weight: 0.0
testing_fraction: 0.3
fully_random_fraction: 0.05
low:
  gamma: 0.99
  alpha: 0.0010090475713801178
  tau: 0.2030684125734452
  lr: 0.00021467663668346432
  hidden:
  - 32
  - 32
  batch_size: 1024
  grad_steps_per_env_step: 0.07
  learning_starts: 0
  her_strategy: future
  n_hindsight_goals: 4
  force_negative: true
  buffer_size: null
top:
  gamma: 0.97
  alpha:
  - -0.045676907152379265
  - 0.0
  - 0.001
  tau: 0.2030684125734452
  lr: 0.00021467663668346432
  hidden:
  - 32
  - 32
  batch_size: 1024
  grad_steps_per_env_step: 0.07
  learning_starts: 0
  her_strategy: future
  n_hindsight_goals: 3
  force_negative: true
  buffer_size: null
members:
- seed: 3
  quantile: 0.05
  window: 1000
  srd_multiplier: 1.0
  goal_tolerance_scale: 1.0
  srd_epsilon: null
- seed: 4
  quantile: 0.05
  window: 1000
  srd_multiplier: 1.0
  goal_tolerance_scale: 1.0
  srd_epsilon: null
- seed: 5
  quantile: 0.05
  window: 1000
  srd_multiplier: 1.0
  goal_tolerance_scale: 1.0
  srd_epsilon: null
- seed: 6
  quantile: 0.05
  window: 1000
  srd_multiplier: 1.0
  goal_tolerance_scale: 1.0
  srd_epsilon: null
- seed: 7
  quantile: 0.05
  window: 1000
  srd_multiplier: 1.0
  goal_tolerance_scale: 1.0
  srd_epsilon: null
low_budget: null
delta_t_max: null
deterministic_subgoal_tests: false
srd_criterion: grouped
srd_floor: 1.0e-06
checkpoint_every: 20
eval_first: false
capacity_steps: null
env_settings: null
versions:
  python: 3.11.7
  platform: Linux-6.18.44-fc-v3296-x86_64-with-glibc2.36
  asrd_commit: 4302af733cfafdd874a9402381434f74602b3145
  cpu: AMD EPYC
  torch_cpu_capability: AVX2
  asrd: 0.1.0
  torch: 2.13.0+cpu
  numpy: 2.4.6
  gymnasium: 1.4.0
  gymnasium-robotics: 1.4.2
  mujoco: 4.1.0
  pymunk: 7.4.0
  run_folder_format: 1
