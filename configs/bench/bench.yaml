# qplan bench (docs/ompl-bridge.md, "qplan bench"): every planner on the same tasks.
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
  # The known map is wrong: 5 cells of each task's optimal path are obstacles
  # in the true world (each leaving a detour of at most 4 cells), which the
  # planners execute in. Global-only planners execute their plan blind.
  room-32-32-4-new5:
    map: ../../tests/data/real_maps/movingai/room-32-32-4.map
    scenario: ../../tests/data/real_maps/movingai/room-32-32-4-random-1.scen
    new_obstacles: {count: 5, placement: on_path, max_detour: 4, seed: 1}
    planners: &unknown_obstacle_planners
      [GridAStar, RRTConnect, GridAStar-replanning, DoubleBPQ-qplan, DoubleBPQ-qplan-rooms,
       Hybrid-qplan, Hybrid-astar-qplan]
  maze-32-32-2-new5:
    map: ../../tests/data/real_maps/movingai/maze-32-32-2.map
    scenario: ../../tests/data/real_maps/movingai/maze-32-32-2-random-1.scen
    new_obstacles: {count: 5, placement: on_path, max_detour: 4, seed: 1}
    planners: *unknown_obstacle_planners
  # Maps without a .scen: start/goal pairs drawn by seed among the cells free
  # for the robot, each joined by grid A* without corner cutting
  # (maps::drawReachableTasks); min_distance in cells between the centres.
  turtlebot3:                          # ROS map_server, 384x384 cells of 0.05 m, unknown = occupied
    map: ../../tests/data/real_maps/ros/turtlebot3/map.yaml
    tasks: {count: 50, seed: 1, min_distance: 20}
  turtlebot3-new5:                     # the same tasks, 5 cells of each optimal path unknown
    map: ../../tests/data/real_maps/ros/turtlebot3/map.yaml
    tasks: {count: 50, seed: 1, min_distance: 20}
    new_obstacles: {count: 5, placement: on_path, max_detour: 4, seed: 1}
    planners: *unknown_obstacle_planners
  ompl-thin-maze:                      # OMPL's maze image, 450x450
    map: ../../tests/data/real_maps/ompl/thin.ppm
    tasks: {count: 20, seed: 1, min_distance: 40}
  arena:                               # MovingAI Dragon Age map, 49x49, every .scen row
    map: ../../tests/data/real_maps/movingai/arena.map
    scenario: ../../tests/data/real_maps/movingai/arena.map.scen

planners:
  GridAStar: {type: grid_astar}      # the optimal yardstick
  # Grid A* that senses 3 cells around the robot (the qplan policies' view)
  # and re-plans when its path is blocked: the classical baseline when the
  # known map is wrong; grid A* itself where it is right.
  GridAStar-replanning: {type: grid_astar_replanning, sensor_range: 3}
  RRTConnect: {type: ompl}
  LazyPRM: {type: ompl, time_limit: 0.5}
  KPIECE1: {type: ompl}
  # Anytime planners refine until their time limit (OMPL's default objective,
  # path length, has no cost threshold), so their time is the limit.
  RRTstar: {type: ompl, time_limit: 0.1}
  PRMstar: {type: ompl, time_limit: 0.1}
  BITstar: {type: ompl, time_limit: 0.1}
  # The learned planners: the curricula's dense-stage weights of both config sets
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
  # Grid A*'s global path, driven by the same policy; waypoints every 2 cells
  # (tuned on generated dense maps of seed 99, never on these task sets).
  Hybrid-astar-qplan:
    type: hybrid
    global_planner: grid_astar
    waypoint_spacing: 2
    config: ../../docs/results/curriculum/qplan/double_bp_q/dense/config.yaml
    weights: ../../docs/results/curriculum/qplan/double_bp_q/dense/weights.qpw
  # docs/beyond-the-paper.md §11: a purely local policy with turning in place
  # (environment.actions: paper3_plus_spin in its config), trained by
  # configs/qplan/curriculum_rooms.yaml on generated rooms, mazes, corridors
  # and random maps (corner_cutting: forbid), never on these task sets.
  DoubleBPQ-qplan-rooms:
    type: policy
    config: ../../docs/results/curriculum/rooms/double_bp_q/mixed/config.yaml
    weights: ../../docs/results/curriculum/rooms/double_bp_q/mixed/weights.qpw
