# qplan recommended special stage: U traps and walls, from the empty stage.
# The sensor_rule mask (Table 1's rule on all 64 readings) replaces table1.
base: empty.yaml

environment:
  generator: special
  min_start_goal_distance: 10  # the same maps as configs/paper/special.yaml
  special:
    shapes: [u_trap, wall, mixed]
    trap_width: [3, 5]
    trap_depth: [2, 4]
    wall_length: [5, 9]

policy:
  greedy_probability: {start: 0.2, end: 0.95, increment_per_learn_call: 0.001}  # paper: epsilon

replay:
  capacity: 30000

training:
  episodes: 1500
  count_roaming_episodes: false
