# qplan bench (issue #4 §6): every planner on the same tasks, in one run.
# Paths are relative to this file.
seed: 0               # the generated tasks are the curriculum's test tasks 0..N-1
robot_radius: 0.25    # cells: a circle of r < 0.5 moves like corner_cutting: forbid,
                      # the rule of MovingAI's optimal lengths
time_limit: 1.0       # seconds per query, unless a planner sets its own

task_sets:
  dense-21x21:
    environment: ../qplan/dense.yaml   # grid_env's dense generator (20% obstacles)
    tasks: 200
  empty-32-32:
    map: ../../tests/data/real_maps/movingai/empty-32-32.map
    scenario: ../../tests/data/real_maps/movingai/empty-32-32-random-1.scen
  random-32-32-10:
    map: ../../tests/data/real_maps/movingai/random-32-32-10.map
    scenario: ../../tests/data/real_maps/movingai/random-32-32-10-random-1.scen
  room-32-32-4:
    map: ../../tests/data/real_maps/movingai/room-32-32-4.map
    scenario: ../../tests/data/real_maps/movingai/room-32-32-4-random-1.scen
  maze-32-32-2:
    map: ../../tests/data/real_maps/movingai/maze-32-32-2.map
    scenario: ../../tests/data/real_maps/movingai/maze-32-32-2-random-1.scen

planners:
  GridAStar: {type: grid_astar}      # the optimal yardstick
  RRTConnect: {type: ompl}
  LazyPRM: {type: ompl, time_limit: 0.5}
  KPIECE1: {type: ompl}
  # Anytime planners refine until their time limit (OMPL's default objective,
  # path length, has no cost threshold), so their time is the limit.
  RRTstar: {type: ompl, time_limit: 0.1}
  PRMstar: {type: ompl, time_limit: 0.1}
  BITstar: {type: ompl, time_limit: 0.1}
  # The learned planners: issue #3's dense-stage weights of both config sets
  # (trained with corner_cutting: allow), ...
  DoubleBPQ-qplan:
    type: policy
    config: ../../docs/results/curriculum/qplan/double_bp_q/dense/config.yaml
    weights: ../../docs/results/curriculum/qplan/double_bp_q/dense/weights.qpw
  TabularDQ-qplan:
    type: policy
    config: ../../docs/results/curriculum/qplan/double_q_tabular/dense/config.yaml
    weights: ../../docs/results/curriculum/qplan/double_q_tabular/dense/weights.qpw
  DoubleBPQ-paper:
    type: policy
    config: ../../docs/results/curriculum/paper/double_bp_q/dense/config.yaml
    weights: ../../docs/results/curriculum/paper/double_bp_q/dense/weights.qpw
  TabularDQ-paper:
    type: policy
    config: ../../docs/results/curriculum/paper/double_q_tabular/dense/config.yaml
    weights: ../../docs/results/curriculum/paper/double_q_tabular/dense/weights.qpw
  # The paper's 5-value state cannot see the side cells a diagonal step
  # passes under `forbid`; with the motion-validator mask it never tries one.
  DoubleBPQ-paper-mv:
    type: policy
    config: ../../docs/results/curriculum/paper/double_bp_q/dense/config.yaml
    weights: ../../docs/results/curriculum/paper/double_bp_q/dense/weights.qpw
    motion_validator_mask: true
  TabularDQ-paper-mv:
    type: policy
    config: ../../docs/results/curriculum/paper/double_q_tabular/dense/config.yaml
    weights: ../../docs/results/curriculum/paper/double_q_tabular/dense/weights.qpw
    motion_validator_mask: true
  # RRTConnect's global path, driven by the qplan Double BP Q policy.
  Hybrid-qplan:
    type: hybrid
    config: ../../docs/results/curriculum/qplan/double_bp_q/dense/config.yaml
    weights: ../../docs/results/curriculum/qplan/double_bp_q/dense/weights.qpw
  # Issue #11 §5: a purely local policy with turning in place
  # (environment.actions: paper3_plus_spin in its config), trained by
  # configs/qplan/curriculum_rooms.yaml on generated rooms, mazes, corridors
  # and random maps (corner_cutting: forbid), never on these task sets.
  DoubleBPQ-qplan-rooms:
    type: policy
    config: ../../docs/results/curriculum/rooms/double_bp_q/mixed/config.yaml
    weights: ../../docs/results/curriculum/rooms/double_bp_q/mixed/weights.qpw
