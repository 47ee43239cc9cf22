# A short training run with the range8 sensor: obstacle-free 21x21 grids,
# Double BP Q with uniform replay, sensor_rule mask (range8 maps its three
# forward rays to the three actions). About 10 s on one core; enough for
# plan_one_query, not a tuned result.
seed: 1

environment:
  plugin: grid_env
  generator: empty
  width: 21
  height: 21
  max_steps: 168
  mask: sensor_rule
  sensor:
    plugin: range8            # this project's plugin (QPLAN_PLUGIN_PATH=<build dir>)
    range: 5
    goal_distance_max: 30

policy:
  plugin: double_bp_q
  hidden: [32]
  lr: 0.001
  gamma: 0.95
  replace_size: 20
  epsilon: {start: 0.5, end: 0.95, increment: 0.002}

replay:
  plugin: replay_uniform
  capacity: 5000

training:
  episodes: 200
  start_step: 500
  batch_size: 64
  learn_step: 50
  eval_episodes: 20
  test_episodes: 50
