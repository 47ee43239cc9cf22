# The config qplan-empty-seed1.qpw was trained with (configs/qplan/empty.yaml at
# commit d68f99e, issue #2): ego_patch radius 2 without the occupancy patch.
# qplan recommended: obstacle-free 21x21 maps. Same tasks and test set as
# configs/paper/empty.yaml; every open choice made for the result, and three
# departures from the paper, each measured in docs/beyond-the-paper.md:
#   - sensor ego_patch: the paper's 5 values plus a one-hot egocentric goal
#     patch (the 5-value state makes Q* near the goal too hard to fit);
#   - a dueling 64-64 network, and a reward with a path-length cost instead of
#     eq. 8's obstacle term (eq. 8's own optimum is ~8% longer than shortest);
#   - the sensor_rule mask (never step into a cell the sensor reads as blocked).
seed: 1

environment:
  plugin: grid_env
  generator: empty
  width: 21
  height: 21
  min_start_goal_distance: 5
  max_steps: 168
  corner_cutting: allow
  mask: sensor_rule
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
    patch_radius: 2
    occupancy_patch: false    # empty maps: nothing to see

policy:
  plugin: double_bp_q
  hidden: [64, 64]
  activation: relu
  dueling: true
  optimizer: adam
  lr: 0.001
  gamma: 0.95
  replace_size: 20
  epsilon: {start: 0.0, end: 0.95, increment: 0.001}

replay:
  plugin: replay_uniform
  capacity: 20000

training:
  episodes: 1000
  start_step: 3000
  batch_size: 256
  learn_every: 1
  learn_step: 50
  eval_episodes: 200
  keep_best: true
  test_episodes: 1000
