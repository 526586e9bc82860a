# HAC on Gymnasium-Robotics' AntMaze_UMaze-v5: the UR5Reacher preset (the built-in MuJoCo reaching task
# with small nets and position-like subgoals) with its 25 env steps per subgoal kept: top_budget 28 = 700/25,
# child_failure_penalty -top_budget as in every built-in preset.
# The episode ends at the goal (continuing_task false), as in the built-in envs.
# The ant's observation without contact forces (27 values, as in AntMaze v4).
env: AntMaze_UMaze-v5
algo: hac
steps: 500000
test_frequency: 20
n_test_episodes: 20
seed: 3859
top_budget: 28
child_failure_penalty: -28.0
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
env_settings:
  kwargs: {continuing_task: false, include_cfrc_ext_in_observation: false}
  subgoal_low: [-6.0, -6.0]  # the free cells of the maze (side 4, centres at -4, 0, 4) end at its outer walls, +-6
  subgoal_high: [6.0, 6.0]
  epsilon0: [0.45, 0.45]  # the maze's own success radius 0.45, per dimension (it has no distance_threshold)
  episode_length: null  # the spec's max_episode_steps, 700
