seed: 1
environment:
  plugin: grid_env            # 21x21 obstacle-free tasks by default
  mask: none                  # or sensor_rule, table1, motion_valid, or a list
  sensor: {plugin: sector3}   # the paper's 5-value state
policy:
  plugin: double_bp_q         # 5 -> 13 -> 3 MLPs, Double-DQN target
replay:
  plugin: replay_per          # or replay_uniform
training:
  episodes: 600
