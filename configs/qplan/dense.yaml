# qplan recommended dense stage: 20% single-cell obstacles, from sparse.
base: empty.yaml

environment:
  generator: dense
  obstacle_density: 0.20      # the same maps as configs/paper/dense.yaml

policy:
  greedy_probability: {start: 0.2, end: 0.95, increment_per_learn_call: 0.001}  # paper: epsilon

replay:
  capacity: 40000

training:
  episodes: 3000
  count_roaming_episodes: false
