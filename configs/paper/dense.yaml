# Paper-faithful dense stage (paper §5.3, Table 4), initialised from sparse.
base: empty.yaml

environment:
  generator: dense
  # Open (docs/paper-mapping.md §10: 15-25%); the reference run's value.
  obstacle_density: 0.20

policy:
  epsilon: {start: 0.2, end: 0.95, increment: 0.0005}  # Table 4: eps_0 0.2, eps_i 0.0005 (qplan: greedy_probability)

replay:
  capacity: 40000             # Table 4 m_size

training:
  episodes: 2000              # Table 4
  start_step: 10000           # Table 4 (qplan: roaming_steps)
