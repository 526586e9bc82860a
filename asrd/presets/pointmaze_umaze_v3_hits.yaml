# HITS on Gymnasium-Robotics' PointMaze_UMaze-v3: the UR5Reacher preset (the built-in MuJoCo reaching task
# with small nets and position-like subgoals) with its 25 env steps per subgoal kept: top_budget 12 = 300/25,
# child_failure_penalty -top_budget as in every built-in preset, and the top level's target entropy scaled by
# its action dimensions (3 here, 7 on UR5Reacher).
# The episode ends at the goal (continuing_task false), as in the built-in envs.
env: PointMaze_UMaze-v3
algo: hits
steps: 500000
test_frequency: 20
n_test_episodes: 20
seed: 3859
top_budget: 12
child_failure_penalty: -12.0
delta_t_aux_weight: 4.346941556517667
low:
  gamma: 0.99
  alpha: 0.0005317222522776922
  tau: 0.027263311954991754
  lr: 0.0004968380769591525
  hidden: [64, 64, 64]
  batch_size: 1024
  grad_steps_per_env_step: 0.07
  learning_starts: 0
  her_strategy: future
  n_hindsight_goals: 3
  force_negative: false
  buffer_size: null
top:
  gamma: 0.97
  alpha: [-5.667351455201489, 0.0, 0.001]
  tau: 0.027263311954991754
  lr: 0.0004968380769591525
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
  kwargs: {continuing_task: false}
  subgoal_low: [-1.5, -1.5]  # the free cells of the maze (side 1, centres at -1, 0, 1) end at its outer walls, +-1.5
  subgoal_high: [1.5, 1.5]
  epsilon0: [0.45, 0.45]  # the maze's own success radius 0.45, per dimension (it has no distance_threshold)
  episode_length: null  # the spec's max_episode_steps, 300
