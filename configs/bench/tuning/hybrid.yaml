# Tuning the hybrid planner's settings on generated maps and seeds
# the bench of record never uses (it draws the test tasks of seed 0; these are
# seed 99). Result: docs/ompl-bridge.md, the `simplify_global` row.
seed: 99
robot_radius: 0.25
time_limit: 1.0
task_sets:
  dense-tune:
    environment: ../../qplan/dense.yaml
    tasks: 150
  dense-tune-new5:
    environment: ../../qplan/dense.yaml
    tasks: 150
    new_obstacles: {count: 5, placement: on_path, max_detour: 4, seed: 99}
planners:
  H-s3-simp:
    type: hybrid
    global_planner: grid_astar
    config: ../../../docs/results/curriculum/qplan/double_bp_q/dense/config.yaml
    weights: ../../../docs/results/curriculum/qplan/double_bp_q/dense/weights.qpw
  H-s3-raw:
    type: hybrid
    global_planner: grid_astar
    simplify_global: false
    config: ../../../docs/results/curriculum/qplan/double_bp_q/dense/config.yaml
    weights: ../../../docs/results/curriculum/qplan/double_bp_q/dense/weights.qpw
  H-s2-raw:
    type: hybrid
    global_planner: grid_astar
    simplify_global: false
    waypoint_spacing: 2
    config: ../../../docs/results/curriculum/qplan/double_bp_q/dense/config.yaml
    weights: ../../../docs/results/curriculum/qplan/double_bp_q/dense/weights.qpw
  H-s1.5-raw:
    type: hybrid
    global_planner: grid_astar
    simplify_global: false
    waypoint_spacing: 1.5
    config: ../../../docs/results/curriculum/qplan/double_bp_q/dense/config.yaml
    weights: ../../../docs/results/curriculum/qplan/double_bp_q/dense/weights.qpw
