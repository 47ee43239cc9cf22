# Paper-faithful special stage (paper §5.4, Table 5): U traps opening toward
# the robot and walls across the start-goal line, with the Table 1 rules
# (docs/paper-mapping.md §9: the paper configs use table1 here and nowhere else).
# Initialised from the empty stage.
base: empty.yaml

environment:
  generator: special
  min_start_goal_distance: 10  # room for a trap between start and goal
  mask: table1                 # configs/rules/table1.csv
  special:
    shapes: [u_trap, wall, mixed]
    trap_width: [3, 5]
    trap_depth: [2, 4]
    wall_length: [5, 9]

policy:
  epsilon: {start: 0.0, end: 0.95, increment: 0.002}   # Table 5: eps_i 0.002 (qplan: greedy_probability)

replay:
  capacity: 30000             # Table 5 m_size

training:
  episodes: 800               # Table 5
  start_step: 6000            # Table 5 (qplan: roaming_steps)
