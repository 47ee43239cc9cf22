# CrowdNav++'s setting (Shuijing725/CrowdNav_Prediction_AttnGraph
# crowd_nav/configs/config.py, crowd_sim/envs/crowd_sim_var_num.py, the
# environment of its tests, crowd_sim/envs/crowd_sim.py and
# crowd_nav/policy/orca.py; docs/crowd.md, "Published settings"):
# 20 ORCA humans in circle crossing of radius 6*sqrt(2) m, each starting on
# the circle plus a noise of U[0, 2) m per axis and walking to the antipode,
# with randomised attributes (radius U(0.3, 0.5) m, preferred speed
# U(0.5, 1.5) m/s: ORCA's unit preferred velocity makes them walk at
# min(1, v_pref) and avoid at up to v_pref); a human that arrives is
# replaced by a new one, and every 5 s each changes its goal with chance
# 0.5; the invisible robot (radius 0.3 m, 1 m/s, holonomic) starts and ends
# at uniform points of [-6, 6]^2 (arena_size) at least 8 m apart; ORCA
# safety_space 0.15; discomfort distance 0.25 m; time_limit 50 with the
# episode ending at global_time >= time_limit - 1, hence 49 here.
environment:
  plugin: crowd_env
  scenario: circle_crossing
  circle_radius: 8.48528137423857
  dt: 0.25
  time_limit: 49
  discomfort_distance: 0.25
  robot:
    radius: 0.3
    preferred_speed: 1
    kinematics: holonomic
    visible: false
    placement: uniform
    placement_half_width: 6     # config.py sim.arena_size
    min_start_goal_distance: 8  # crowd_sim_var_num.py generate_robot_humans
  humans:
    count: 20
    model: orca
    radius_min: 0.3
    radius_max: 0.5
    speed_min: 0.5
    speed_max: 1.5
    start_noise: positive       # crowd_sim_var_num.py: U[0, 2) m per axis
    respawn_on_arrival: true    # end_goal_changing (holonomic): a new circle-crossing human
    goal_change_period: 5       # random_goal_changing every 5 s ...
    goal_change_chance: 0.5     # ... with goal_change_chance each
    speed_cap: 1          # CrowdNav++'s orca.py: a unit preferred velocity, so humans walk at min(1, v_pref) ...
    max_speed: drawn      # ... and avoid at up to v_pref (RVO2's maxSpeed)
  actions:
    speeds: 5       # CrowdNav's 5 speeds x 16 headings + stop (CrowdNav++'s robot is continuous)
    headings: 16
  reward:
    success: 10
    collision: -20
    discomfort_penalty_factor: 10
    progress: 2     # CrowdNav++'s potential reward, 2 x the approach in metres
  orca:
    neighbor_distance: 10
    max_neighbors: 20     # CrowdNav++'s orca.py: max_neighbors = len(human_states)
    time_horizon: 5
    time_horizon_obstacles: 5
    radius_margin: 0.16   # 0.01 + safety_space 0.15
  social_force: {A: 2, B: 1, KI: 1}
  sensor:
    plugin: agent_states
    humans: 20
    range: 5          # CrowdNav++ robot.sensor_range
    goal_range: 25
    max_speed: 1.5
    max_radius: 0.5
