# point_world with the paper's sector3 sensor and Double BP Q, a budget that
# trains in a few seconds. Used by test/test_point_world_cli.cpp; the
# environment values are the plugin's defaults (README.md), spelled out.
seed: 1

environment:
  plugin: point_world
  size: 12                    # the square [0, 12]^2
  obstacles: 2                # discs per task
  radius_min: 0.5
  radius_max: 1.5
  clearance: 2                # free gap between discs and to the walls
  step: 1                     # move length per action (also the sensor's sample spacing)
  turn_deg: 45
  goal_radius: 1
  min_start_goal_distance: 4
  max_steps: 48
  reward:
    r_target: 10
    r_collision: -10
    progress: 1               # per step length of approach to the goal
    step_cost: 0.05
  sensor:
    plugin: sector3
    range: 3
    goal_distance_max: 17     # the square's diagonal, in steps

policy:
  plugin: double_bp_q
  hidden: [16]
  activation: relu
  optimizer: adam
  lr: 0.003
  gamma: 0.9
  replace_size: 20
  epsilon: {start: 0.2, end: 0.95, increment: 0.002}

replay:
  plugin: replay_uniform
  capacity: 5000

training:
  episodes: 1000
  start_step: 300
  batch_size: 32
  learn_every: 1
  learn_step: 200
  eval_episodes: 20
  keep_best: true
  test_episodes: 200
