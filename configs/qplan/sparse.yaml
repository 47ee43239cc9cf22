# qplan recommended sparse stage: the empty stage's recipe on 7% single-cell
# obstacles, initialised from it. The sensor's occupancy patch sees the
# obstacles the 5-value state only hints at.
base: empty.yaml

environment:
  generator: sparse
  obstacle_density: 0.07      # the same maps as configs/paper/sparse.yaml

policy:
  greedy_probability: {start: 0.2, end: 0.95, increment_per_learn_call: 0.001}  # paper: epsilon

training:
  episodes: 1500
  count_roaming_episodes: false
