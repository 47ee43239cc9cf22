# qplan rooms curriculum, first stage (docs/beyond-the-paper.md §11): a purely local policy
# for rooms and corridors, with turning in place, learns to drive to the goal
# on obstacle-free 32x32 maps. The robot of `qplan bench` (corner_cutting:
# forbid, the rule of a circle of radius < 0.5 cells) and the five actions of
# paper3_plus_spin: the paper's three forward-moving actions plus turning 90°
# in place to either side. Not a paper config: docs/beyond-the-paper.md,
# "A purely local policy". Trained only on generated maps; the MovingAI bench maps
# are its test set. The later stages (rooms.yaml, rooms_mixed.yaml) inherit
# everything but the maps and the budget.
seed: 11

environment:
  plugin: grid_env
  actions: paper3_plus_spin
  generator: empty
  width: 32
  height: 32
  min_start_goal_distance: 4
  max_steps: 300              # qplan bench's PolicyPlanner budget
  corner_cutting: forbid
  mask: [motion_valid]        # never collide; no dead_end: a robot that turns has none
  memory_patch_radius: 3      # 7x7 egocentric patch of visited cells
  reward:
    r_target: 30
    r_obstacle: -10
    mu: 0.2
    eta: 1.0e9                # obstacle term off: the mask prevents collisions
    length_cost: 1.0          # per unit of path length
    spin_cost: 1.0            # per turn in place: as much as a cell of path
    revisit_cost: 0.5         # per step into a cell visited before (needs the memory patch)
  sensor:
    plugin: ego_patch
    range: 3
    goal_distance_max: 45     # the 32x32 map's diagonal
    patch_radius: 3
    occupancy_patch: true

policy:
  plugin: double_bp_q
  hidden: [64, 64]
  activation: relu
  dueling: true
  optimizer: adam
  lr: 0.001
  gamma: 0.95
  target_update_period: 20
  greedy_probability: {start: 0.0, end: 0.95, increment_per_learn_call: 0.00005}

replay:
  plugin: replay_uniform
  capacity: 30000

training:
  episodes: 300
  roaming_steps: 3000
  batch_size: 128
  learn_every: 2
  learn_calls_per_round: 500
  eval_episodes: 100
  keep_best: true
  test_episodes: 200
