# HAC on an external goal env without a preset of its own: the UR5Reacher preset (a MuJoCo
# reaching task: goal positions, small nets), with the budgets derived from the episode length L:
# top_budget null = ceil(sqrt(L)), child_failure_penalty null = -top_budget (as in every built-in preset).
env: null  # the env id, set by asrd.config.load_preset
algo: hac
steps: 500000
test_frequency: 20
n_test_episodes: 20
seed: 3859
top_budget: null
child_failure_penalty: null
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
env_settings:  # null: derived from the env (see envs/external.py); kwargs go to its constructor
  kwargs: {}
  subgoal_low: null
  subgoal_high: null
  epsilon0: null
  episode_length: null
