seed: 11
environment:
  plugin: grid_env
  actions: paper3_plus_spin
  generator: rooms
  width: 32
  height: 32
  min_start_goal_distance: 4
  max_steps: 300
  corner_cutting: forbid
  mask: [motion_valid]
  memory_patch_radius: 3
  reward:
    r_target: 30
    r_obstacle: -10
    mu: 0.2
    eta: 1.0e9
    length_cost: 1.0
    spin_cost: 1.0
    revisit_cost: 0.5
    r_dead_end: -1e+01
    shaping: "eq8"
  sensor:
    plugin: ego_patch
    range: 3
    goal_distance_max: 45
    patch_radius: 3
    occupancy_patch: true
  rooms:
    room_size: [3, 7]
    door_width: [1, 2]
    extra_door_probability: 0.3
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
    start: 0.3
    end: 0.95
    increment_per_learn_call: 0.00005
  precision: "float64"
  grad_clip_norm: 0
  optimizer_epsilon: 1e-08
  transfer_l2: 0
replay:
  plugin: replay_uniform
  capacity: 30000
training:
  episodes: 1500
  roaming_steps: 3000
  batch_size: 128
  learn_every: 2
  learn_calls_per_round: 500
  eval_episodes: 100
  keep_best: true
  test_episodes: 500
  count_roaming_episodes: false
  test_seed: 0
  stop_at_success: 1.1
  checkpoint_every: 10
  checkpoint_seconds: 3e+01
init_weights: "/work/main/runs/main/rooms/double_bp_q/empty/weights.qpw"
