seed: 1
environment:
  plugin: grid_env
  generator: special
  width: 21
  height: 21
  min_start_goal_distance: 10
  max_steps: 168
  corner_cutting: allow
  mask: table1
  reward:
    r_target: 30
    r_obstacle: -10
    mu: 0.1
    eta: 100
    r_dead_end: -1e+01
    length_cost: 0
    shaping: "eq8"
  sensor:
    plugin: sector3
    range: 3
    goal_distance_max: 30
    step: 0
  special:
    shapes: [u_trap, wall, mixed]
    trap_width: [3, 5]
    trap_depth: [2, 4]
    wall_length: [5, 9]
  start_heading: "toward_goal"
  rules_file: "/tmp/snap/share/qplan/rules/table1.csv"
  memory_patch_radius: 0
  augmenters: []
policy:
  plugin: double_bp_q
  hidden: [13]
  activation: relu
  optimizer: adam
  lr: 0.001
  gamma: 0.95
  target_update_period: 20
  greedy_probability:
    start: 0.0
    end: 0.95
    increment_per_learn_call: 0.002
  dueling: false
  precision: "float64"
  grad_clip_norm: 0
  optimizer_epsilon: 1e-08
  transfer_l2: 0
replay:
  plugin: replay_per
  capacity: 30000
  alpha: 0.6
  beta_start: 0.4
  variant: "proportional"
  priority_epsilon: 0.001
  priority_clip: 0
training:
  episodes: 800
  roaming_steps: 6000
  count_roaming_episodes: false
  batch_size: 256
  learn_every: 1
  learn_calls_per_round: 50
  eval_episodes: 100
  keep_best: true
  test_episodes: 1000
  test_seed: 0
  stop_at_success: 1.1
  checkpoint_every: 10
  checkpoint_seconds: 3e+01
init_weights: "/work/main/runs/main/paper/double_bp_q/empty/weights.qpw"
