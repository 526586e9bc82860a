env: pendulum
algo: hac
steps: 300000
test_frequency: 5
n_test_episodes: 20
seed: 3295
top_budget: 27
child_failure_penalty: -27.0
delta_t_aux_weight: 0.0
testing_fraction: 0.3
fully_random_fraction: 0.05
low:
  gamma: 0.99
  alpha: 9.59335085594554e-05
  tau: 0.016975014722561594
  lr: 0.0017074162269884135
  hidden:
  - 32
  - 32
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
  hidden:
  - 32
  - 32
  batch_size: 256
  grad_steps_per_env_step: 1.0
  learning_starts: 0
  her_strategy: future
  n_hindsight_goals: 3
  force_negative: true
  buffer_size: null
members:
- seed: 0
  quantile: 0.05
  window: 1000
  srd_multiplier: 1.0
  goal_tolerance_scale: 1.0
  srd_epsilon: null
- seed: 1
  quantile: 0.05
  window: 1000
  srd_multiplier: 1.0
  goal_tolerance_scale: 1.0
  srd_epsilon: null
- seed: 2
  quantile: 0.05
  window: 1000
  srd_multiplier: 1.0
  goal_tolerance_scale: 1.0
  srd_epsilon: null
- seed: 0
  quantile: 0.1
  window: 1000
  srd_multiplier: 1.0
  goal_tolerance_scale: 1.0
  srd_epsilon: null
- seed: 1
  quantile: 0.1
  window: 1000
  srd_multiplier: 1.0
  goal_tolerance_scale: 1.0
  srd_epsilon: null
- seed: 2
  quantile: 0.1
  window: 1000
  srd_multiplier: 1.0
  goal_tolerance_scale: 1.0
  srd_epsilon: null
- seed: 0
  quantile: 0.25
  window: 1000
  srd_multiplier: 1.0
  goal_tolerance_scale: 1.0
  srd_epsilon: null
- seed: 1
  quantile: 0.25
  window: 1000
  srd_multiplier: 1.0
  goal_tolerance_scale: 1.0
  srd_epsilon: null
- seed: 2
  quantile: 0.25
  window: 1000
  srd_multiplier: 1.0
  goal_tolerance_scale: 1.0
  srd_epsilon: null
- seed: 0
  quantile: 0.5
  window: 1000
  srd_multiplier: 1.0
  goal_tolerance_scale: 1.0
  srd_epsilon: null
- seed: 1
  quantile: 0.5
  window: 1000
  srd_multiplier: 1.0
  goal_tolerance_scale: 1.0
  srd_epsilon: null
- seed: 2
  quantile: 0.5
  window: 1000
  srd_multiplier: 1.0
  goal_tolerance_scale: 1.0
  srd_epsilon: null
- seed: 0
  quantile: 0.75
  window: 1000
  srd_multiplier: 1.0
  goal_tolerance_scale: 1.0
  srd_epsilon: null
- seed: 1
  quantile: 0.75
  window: 1000
  srd_multiplier: 1.0
  goal_tolerance_scale: 1.0
  srd_epsilon: null
- seed: 2
  quantile: 0.75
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
  platform: Linux-6.18.44-fc-v4990-x86_64-with-glibc2.36
  asrd_commit: 845289f08c6e70e545ffde44700fd739ff5e3847
  cpu: AMD EPYC
  torch_cpu_capability: AVX512
  asrd: 0.1.0
  torch: 2.13.0+cpu
  numpy: 2.4.6
  gymnasium: 1.4.0
  gymnasium-robotics: 1.4.2
  mujoco: 4.2.0
  pymunk: 7.4.0
  run_folder_format: 1
