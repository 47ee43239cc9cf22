# qplan recommended: obstacle-free 21x21 maps. Same tasks and test set as
# configs/paper/empty.yaml; every open choice made for the result, and three
# departures from the paper, each measured in docs/beyond-the-paper.md:
#   - sensor ego_patch: the paper's 5 values plus a one-hot egocentric goal
#     patch (the 5-value state makes Q* near the goal too hard to fit);
#   - a dueling 64-64 network, and a reward with a path-length cost instead of
#     eq. 8's obstacle term (eq. 8's own optimum is ~8% longer than shortest);
#   - the sensor_rule mask (never step into a cell the sensor reads as blocked);
#   - for the obstacle stages, which inherit this file: a memory patch of the
#     cells visited so far (no more greedy loops) and the dead_end lookahead
#     mask (no pockets the three-action turning radius cannot leave). Both are
#     on here too, so that every stage has the same state and weights transfer.
seed: 1

environment:
  plugin: grid_env
  generator: empty
  width: 21
  height: 21
  min_start_goal_distance: 5
  max_steps: 168
  corner_cutting: allow
  mask: [sensor_rule, dead_end]
  dead_end_lookahead: 6       # reads occupancy within 7 cells, a local 15x15 window
  memory_patch_radius: 3      # 7x7 egocentric patch of visited cells
  reward:
    r_target: 30
    r_obstacle: -10
    mu: 0.2
    eta: 1.0e9                # obstacle term off: the mask already prevents collisions
    length_cost: 1.0          # per unit of path length: makes the shortest path optimal
  sensor:
    plugin: ego_patch
    range: 3
    goal_distance_max: 30
    patch_radius: 3           # a 7x7 egocentric patch
    occupancy_patch: true     # the same state on every stage, so weights transfer

policy:
  plugin: double_bp_q
  hidden: [64, 64]
  activation: relu
  dueling: true
  optimizer: adam
  lr: 0.001
  gamma: 0.95
  target_update_period: 20    # learning calls between target copies (paper: replace_size)
  # Probability of the greedy action, rising per learning call (paper: epsilon,
  # with increment for increment_per_learn_call; docs/paper-mapping.md §4).
  greedy_probability: {start: 0.0, end: 0.95, increment_per_learn_call: 0.001}

replay:
  plugin: replay_uniform
  capacity: 20000

training:
  episodes: 1000
  roaming_steps: 3000         # random actions, no learning (paper: start_step)
  batch_size: 256
  learn_every: 1
  learn_calls_per_round: 50   # one evaluation round (paper: learn_step)
  eval_episodes: 200
  keep_best: true
  test_episodes: 1000
