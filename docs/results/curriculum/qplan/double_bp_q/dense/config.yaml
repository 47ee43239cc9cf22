seed: 1
environment:
  plugin: grid_env
  generator: dense
  width: 21
  height: 21
  min_start_goal_distance: 5
  max_steps: 168
  corner_cutting: allow
  mask: [sensor_rule, dead_end]
  dead_end_lookahead: 6
  memory_patch_radius: 3
  reward:
    r_target: 30
    r_obstacle: -10
    mu: 0.2
    eta: 1.0e9
    length_cost: 1.0
    r_dead_end: -1e+01
    shaping: "eq8"
  sensor:
    plugin: ego_patch
    range: 3
    goal_distance_max: 30
    patch_radius: 3
    occupancy_patch: true
  obstacle_density: 0.20
  start_heading: "toward_goal"
  augmenters: []
policy:
  plugin: double_bp_q
  hidden: [64, 64]
  activation: relu
  dueling: true
  optimizer: adam
  lr: 0.001
  gamma: 0.95
  target_update_period: 20
  greedy_probability:
    start: 0.2
    end: 0.95
    increment_per_learn_call: 0.001
  precision: "float64"
  grad_clip_norm: 0
  optimizer_epsilon: 1e-08
  transfer_l2: 0
replay:
  plugin: replay_uniform
  capacity: 40000
training:
  episodes: 3000
  roaming_steps: 3000
  batch_size: 256
  learn_every: 1
  learn_calls_per_round: 50
  eval_episodes: 200
  keep_best: true
  test_episodes: 1000
  count_roaming_episodes: false
  test_seed: 0
  stop_at_success: 1.1
  checkpoint_every: 10
  checkpoint_seconds: 3e+01
init_weights: "/work/main/runs/main/qplan/double_bp_q/sparse/weights.qpw"
