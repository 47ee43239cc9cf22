# map_crossing on MovingAI's room-32-32-4 (tests/data/real_maps/movingai, cells
# read as 1 m): 10 ORCA humans walk between random free points in line of
# sight and pick a new goal on arrival; the robot crosses between two such
# points at least 3 m apart. The local-planning task: no global path.
environment:
  plugin: crowd_env
  scenario: map_crossing
  map: ../../tests/data/real_maps/movingai/room-32-32-4.map
  dt: 0.25
  time_limit: 30
  discomfort_distance: 0.2
  robot: {radius: 0.2, preferred_speed: 0.5, kinematics: holonomic, min_start_goal_distance: 3}
  humans: {count: 10, model: orca, radius_min: 0.2, radius_max: 0.25, speed_min: 0.3, speed_max: 0.5}
  actions: {speeds: 5, headings: 16}
  sensor: {plugin: agent_states, humans: 10, range: 5, goal_range: 25, max_speed: 1, max_radius: 0.5}
