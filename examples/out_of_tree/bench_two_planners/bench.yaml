# Two planners, grid A* and OMPL's RRTConnect, on 6 drawn tasks of a small
# room (the format: docs/ompl-bridge.md). Paths are relative to this file.
seed: 1
robot_radius: 0.25
time_limit: 0.5
task_sets:
  room-12:
    map: room-12.map
    tasks: {count: 6, seed: 1, min_distance: 5}
planners:
  GridAStar: {type: grid_astar}
  RRTConnect: {type: ompl}
