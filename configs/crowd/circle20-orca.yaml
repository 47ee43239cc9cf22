# The orca_robot baseline in circle20's world (world-circle20.yaml), evaluated
# without weights: qplan eval configs/crowd/circle20-orca.yaml --episodes 500 --seed S
base: world-circle20.yaml
policy:
  plugin: orca_robot
  sensing_range: 5     # CrowdNav++ robot.sensor_range: the humans farther away are not seen
  out_of_range: extrapolate   # crowd_sim.py update_last_human_states: unseen humans move on at their last velocity
