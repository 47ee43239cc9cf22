# qplan bench restricted to the MovingAI room and maze maps (docs/beyond-the-paper.md §11):
# the purely local policy with turning in place (DoubleBPQ-qplan-rooms,
# trained by configs/qplan/curriculum_rooms.yaml on generated maps only)
# beside the three-action qplan policy and grid A*. The same task sets, seed,
# robot and planner keys as bench.yaml. Paths are relative to this file.
#   qplan bench configs/bench/bench_rooms.yaml --out runs/bench-rooms
seed: 0
robot_radius: 0.25
time_limit: 1.0

task_sets:
  room-32-32-4:
    map: ../../tests/data/real_maps/movingai/room-32-32-4.map
    scenario: ../../tests/data/real_maps/movingai/room-32-32-4-random-1.scen
  maze-32-32-2:
    map: ../../tests/data/real_maps/movingai/maze-32-32-2.map
    scenario: ../../tests/data/real_maps/movingai/maze-32-32-2-random-1.scen

planners:
  GridAStar: {type: grid_astar}
  RRTConnect: {type: ompl}
  DoubleBPQ-qplan:
    type: policy
    config: ../../docs/results/curriculum/qplan/double_bp_q/dense/config.yaml
    weights: ../../docs/results/curriculum/qplan/double_bp_q/dense/weights.qpw
  # Turning in place, trained: the weights' config says actions: paper3_plus_spin.
  DoubleBPQ-qplan-rooms:
    type: policy
    config: ../../docs/results/curriculum/rooms/double_bp_q/mixed/config.yaml
    weights: ../../docs/results/curriculum/rooms/double_bp_q/mixed/weights.qpw
