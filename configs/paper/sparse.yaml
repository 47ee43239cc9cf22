# Paper-faithful sparse stage (paper §5.2, Table 3): single-cell obstacles,
# initialised from the empty stage by the curriculum. Everything not set here
# is configs/paper/empty.yaml (Table 2 and our open choices).
base: empty.yaml

environment:
  generator: sparse
  # Open (docs/paper-mapping.md §10: 5-10%); the reference run's value.
  obstacle_density: 0.07

policy:
  epsilon: {start: 0.2, end: 0.95, increment: 0.001}   # Table 3: eps_0 0.2 (qplan: greedy_probability)

replay:
  capacity: 30000             # Table 3 m_size

training:
  episodes: 800               # Table 3
  start_step: 5000            # Table 3 (qplan: roaming_steps)
