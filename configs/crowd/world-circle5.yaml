# CrowdNav's test setting (vita-epfl/CrowdNav crowd_nav/configs/env.config and
# crowd_sim/envs/policy/orca.py; docs/crowd.md, "Published settings"):
# 5 ORCA humans in circle crossing of radius 4 m, radii 0.3 m, preferred speed
# 1 m/s, dt 0.25 s, the robot (radius 0.3 m, 1 m/s, holonomic) invisible to the
# humans and crossing from (0, -4) to (0, 4). CrowdNav's episode ends at
# global_time >= time_limit - 1 with time_limit 25, hence 24 here.
environment:
  plugin: crowd_env
  scenario: circle_crossing
  circle_radius: 4
  dt: 0.25
  time_limit: 24
  discomfort_distance: 0.2
  robot:
    radius: 0.3
    preferred_speed: 1
    kinematics: holonomic
    visible: false
    placement: antipodal
  humans:
    count: 5
    model: orca
    radius_min: 0.3
    radius_max: 0.3
    speed_min: 1
    speed_max: 1
  actions:
    speeds: 5      # CrowdNav's 5 exponentially spaced speeds
    headings: 16   # and 16 headings, + stop: CrowdNav's 81 actions
  reward:
    success: 1
    collision: -0.25
    discomfort_penalty_factor: 0.5
  orca:
    neighbor_distance: 10
    max_neighbors: 10
    time_horizon: 5
    time_horizon_obstacles: 5
    radius_margin: 0.01   # CrowdNav: radius + 0.01 + safety_space (0)
  sensor:
    plugin: agent_states
    humans: 5
    range: 10
    goal_range: 15
    max_speed: 1.5
    max_radius: 0.5
