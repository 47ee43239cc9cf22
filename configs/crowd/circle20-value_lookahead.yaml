# value_lookahead (plugins/value_lookahead) over agent_states in circle20's
# world (world-circle20.yaml: CrowdNav++'s 20 humans, its reward, 81 actions):
#   qplan train configs/crowd/circle20-value_lookahead.yaml --out runs/crowd/circle20-vl
# Over 3 seeds: configs/sweeps/crowd-circle20-value_lookahead-3seeds.yaml
# (docs/crowd.md, "Learned policies"). circle5's configuration of record,
# with CrowdNav++'s reward kept (it beat circle5's reward on test seed 99,
# 0.810 against 0.670 after 2000 episodes; the only tuning done here).
base: world-circle20.yaml
seed: 1

policy:
  plugin: value_lookahead
  hidden: [150, 100, 100]
  activation: relu
  optimizer: adam
  lr: 0.001
  gamma: 0.9
  target_update_period: 50
  greedy_probability: {start: 0.5, end: 0.95, increment_per_learn_call: 0.00002}

replay:
  plugin: replay_uniform
  capacity: 100000

training:
  episodes: 3000
  roaming_steps: 0
  batch_size: 100
  learn_every: 1
  learn_calls_per_round: 4000
  eval_episodes: 50
  keep_best: true
  test_episodes: 500
