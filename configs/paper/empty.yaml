# Paper-faithful: obstacle-free 21x21 maps, Table 2 (paper §5.1), mask none.
# Fixed by the paper: the 5-value state (sector3), the 5 -> 13 -> 3 MLP pair
# with a Double-DQN target, PER, dynamic epsilon and every Table 2 number.
# Open choices (docs/paper-mapping.md §2-§6) are ours, each with its reason
# there. Keys use the paper's names; qplan's names (configs/qplan/) are
# accepted too, see docs/paper-mapping.md "Names".
# Sections cited as §N below are those of docs/paper-mapping.md.
seed: 1

environment:
  plugin: grid_env
  generator: empty
  width: 21
  height: 21
  min_start_goal_distance: 5
  max_steps: 168              # 4 * (W + H)
  corner_cutting: allow       # §1 default: the only rule the sensor can fully observe
  mask: none                  # §9: paper configs use none outside the special stage
  reward:                     # eq. 8; constants are open (§3)
    r_target: 30
    r_obstacle: -10
    mu: 0.1
    eta: 100
  sensor:
    plugin: sector3
    range: 3
    goal_distance_max: 30     # D_max, fixed so the state means the same on bigger maps

policy:
  plugin: double_bp_q
  hidden: [13]                # 5 -> 13 -> 3 (paper §3)
  activation: relu            # open
  optimizer: adam             # open
  lr: 0.001                   # Table 2 l_r
  gamma: 0.95                 # Table 2
  replace_size: 20            # Table 2 (qplan name: target_update_period)
  # Table 2 eps_0, eps_end, eps_i. The paper's epsilon is the probability of the
  # greedy action (§4); qplan name: greedy_probability:
  # {start, end, increment_per_learn_call}.
  epsilon: {start: 0.0, end: 0.95, increment: 0.001}

replay:
  plugin: replay_per          # paper §4.3
  capacity: 20000             # Table 2 m_size
  alpha: 0.6
  beta_start: 0.4

training:
  episodes: 600               # Table 2 episode
  start_step: 3000            # Table 2 (qplan name: roaming_steps)
  count_roaming_episodes: false  # open: the episode budget counts from the end of roaming
  batch_size: 256             # Table 2
  learn_every: 1              # one learning call per env step after roaming
  learn_step: 50              # learning calls per round, p_step (qplan name: learn_calls_per_round)
  eval_episodes: 100          # fixed evaluation-curve set, after every round
  keep_best: true             # keep the best evaluation round's weights
  test_episodes: 1000
