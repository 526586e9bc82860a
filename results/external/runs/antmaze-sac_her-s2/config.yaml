env: AntMaze_UMaze-v5
algo: sac_her
steps: 200000
test_frequency: 20
n_test_episodes: 20
seed: 2
members:
- seed: 2
  quantile: null
  window: null
  srd_multiplier: null
  goal_tolerance_scale: 1.0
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
sac:
  learning_rate: 0.0003
  buffer_size: 200000
  learning_starts: 700
  batch_size: 256
  tau: 0.005
  gamma: 0.99
  train_freq: 1
  gradient_steps: 1
  ent_coef: auto
  her:
    n_sampled_goal: 4
    goal_selection_strategy: future
versions:
  python: 3.11.7
  platform: Linux-6.18.44-fc-v4990-x86_64-with-glibc2.36
  asrd_commit: 3c89ffb5c6f2e80d04b8355303b765467d41334d
  cpu: AMD EPYC
  torch_cpu_capability: AVX2
  asrd: 0.1.0
  torch: 2.13.0+cpu
  numpy: 2.4.6
  gymnasium: 1.4.0
  gymnasium-robotics: 1.4.2
  mujoco: 4.2.0
  pymunk: 7.4.0
  stable-baselines3: 2.9.2
  run_folder_format: 1
