seed: 1
environment:
  plugin: grid_env
  generator: sparse
  width: 21
  height: 21
  min_start_goal_distance: 5
  max_steps: 168
  corner_cutting: allow
  mask: none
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
  obstacle_density: 0.07
  start_heading: "toward_goal"
  memory_patch_radius: 0
  augmenters: []
policy:
  plugin: double_q_tabular
  lr: 0.1
  gamma: 0.95
  bins: [4, 4, 4, 8, 8]
  greedy_probability:
    start: 0.2
    end: 0.95
    increment_per_learn_call: 0.001
  initial_q: 0
training:
  episodes: 800
  roaming_steps: 5000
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
init_weights: "/work/main/runs/main/paper/double_q_tabular/empty/weights.qpw"
