# value_lookahead (plugins/value_lookahead: CADRL/SARL's state-value network
# acting by a one-step look-ahead over the crowd world's prediction) over
# agent_states in circle5's world (world-circle5.yaml, CrowdNav's 5-human
# circle crossing and its 81 actions):
#   qplan train configs/crowd/circle5-value_lookahead.yaml --out runs/crowd/circle5-vl
# Over 3 seeds: configs/sweeps/crowd-circle5-value_lookahead-3seeds.yaml
# (docs/crowd.md, "Learned policies"): 0.967 success. Tuned on test seed 99 only (7
# variants, docs/results/crowd/circle5/value_lookahead/README.md); the
# results of record use the default test stream.
base: world-circle5.yaml
seed: 1

environment:
  reward:
    progress: 0.1   # per metre of approach, for training: CrowdNav's sparse reward plus a shaping term

policy:
  plugin: value_lookahead
  hidden: [150, 100, 100]   # CrowdNav's value network
  activation: relu
  optimizer: adam
  lr: 0.001
  gamma: 0.9                # per second at preferred speed, CrowdNav's
  target_update_period: 50
  greedy_probability: {start: 0.5, end: 0.95, increment_per_learn_call: 0.00002}

replay:
  plugin: replay_uniform
  capacity: 100000

training:
  episodes: 5000
  roaming_steps: 0
  batch_size: 100
  learn_every: 1
  learn_calls_per_round: 2000
  eval_episodes: 100
  keep_best: true
  test_episodes: 500
