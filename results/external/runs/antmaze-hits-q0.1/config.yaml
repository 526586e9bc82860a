env: AntMaze_UMaze-v5
algo: hits
steps: 200000
test_frequency: 20
n_test_episodes: 20
seed: 3859
top_budget: 28
child_failure_penalty: -28.0
delta_t_aux_weight: 4.346941556517667
testing_fraction: 0.3
fully_random_fraction: 0.05
low:
  gamma: 0.99
  alpha: 0.0005317222522776922
  tau: 0.027263311954991754
  lr: 0.0004968380769591525
  hidden:
  - 64
  - 64
  - 64
  batch_size: 1024
  grad_steps_per_env_step: 0.07
  learning_starts: 0
  her_strategy: future
  n_hindsight_goals: 3
  force_negative: false
  buffer_size: null
top:
  gamma: 0.97
  alpha:
  - -5.667351455201489
  - 0.0
  - 0.001
  tau: 0.027263311954991754
  lr: 0.0004968380769591525
  hidden:
  - 64
  - 64
  - 64
  batch_size: 1024
  grad_steps_per_env_step: 0.07
  learning_starts: 0
  her_strategy: episode
  n_hindsight_goals: 3
  force_negative: true
  buffer_size: null
members:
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
low_budget: null
delta_t_max: null
deterministic_subgoal_tests: false
srd_criterion: grouped
srd_floor: 1.0e-06
checkpoint_every: 20
eval_first: false
capacity_steps: null
env_settings:
  kwargs:
    continuing_task: false
    include_cfrc_ext_in_observation: false
  subgoal_low:
  - -6.0
  - -6.0
  subgoal_high:
  - 6.0
  - 6.0
  epsilon0:
  - 0.45
  - 0.45
  episode_length: null
versions:
  python: 3.11.7
  platform: Linux-6.18.44-fc-v4990-x86_64-with-glibc2.36
  asrd_commit: 34d16ddaa56e49d0fb6db609f2af94441f2c97f9
  cpu: AMD EPYC
  torch_cpu_capability: AVX2
  asrd: 0.1.0
  torch: 2.13.0+cpu
  numpy: 2.4.6
  gymnasium: 1.4.0
  gymnasium-robotics: 1.4.2
  mujoco: 4.2.0
  pymunk: 7.4.0
  run_folder_format: 1
