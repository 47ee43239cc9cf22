# A short training run with the replay_fifo plugin: the paper's sector3
# sensor on obstacle-free 21x21 grids, Double BP Q. About 10 s on one core;
# a smoke run, not a tuned result.
seed: 1

environment:
  plugin: grid_env
  generator: empty
  width: 21
  height: 21
  max_steps: 168
  mask: sensor_rule
  sensor: {plugin: sector3, range: 3, goal_distance_max: 30}

policy:
  plugin: double_bp_q
  hidden: [32]
  lr: 0.001
  gamma: 0.95
  replace_size: 20
  epsilon: {start: 0.5, end: 0.95, increment: 0.002}

replay:
  plugin: replay_fifo         # this project's plugin (QPLAN_PLUGIN_PATH=<build dir>)
  capacity: 5000
  without_replacement: true

training:
  episodes: 200
  start_step: 500
  batch_size: 64
  learn_step: 50
  eval_episodes: 20
  test_episodes: 50
