# Paper-faithful: obstacle-free 21x21 maps, Table 2 (paper §5.1), mask none.
# Open choices (notes §2-§6) are ours and recorded in docs/paper-mapping.md.
seed: 1

environment:
  plugin: grid_env
  generator: empty
  width: 21
  height: 21
  min_start_goal_distance: 5
  max_steps: 168              # 4 * (W + H), as the reference implementation
  corner_cutting: allow       # notes §1 default; the only reading the sensor can fully observe
  mask: none                  # notes §9: paper configs use none outside the special stage
  reward: {r_target: 10, r_obstacle: -10, mu: 1, eta: 3}
  sensor:
    plugin: sector3
    range: 3
    goal_distance_max: 30     # D_max, fixed so the state means the same on bigger maps

policy:
  plugin: double_bp_q
  hidden: [13]                # 5 -> 13 -> 3
  activation: tanh
  optimizer: adam
  lr: 0.001                   # Table 2 l_r
  gamma: 0.95                 # Table 2
  replace_size: 20            # Table 2
  epsilon: {start: 0.0, end: 0.95, increment: 0.001}   # Table 2 eps_0, eps_end, eps_i

replay:
  plugin: replay_uniform      # PER (paper §4.3) arrives as replay_per with issue #3
  capacity: 20000             # Table 2 m_size

training:
  episodes: 600               # Table 2 episode
  start_step: 3000            # Table 2 start_step
  batch_size: 256             # Table 2
  learn_every: 1              # one learning call per env step after roaming
  learn_step: 50              # learning calls per round of parameter update (p_step)
  eval_episodes: 100
  test_episodes: 1000
