# Double BP Q over agent_states in circle5's world (world-circle5.yaml):
# the first learned try in the crowd, trained end to end with
#   qplan train configs/crowd/circle5.yaml --out runs/crowd/circle5
# Over 3 seeds (configs/sweeps/crowd-circle5-3seeds.yaml) it reaches 0.077
# success on 500 test episodes, below DWA's 0.774 (docs/crowd.md, "Learned
# policies"); the learning targets of the crowd work are far above it.
base: world-circle5.yaml
seed: 1

policy:
  plugin: double_bp_q
  hidden: [128, 128]
  activation: relu
  dueling: true
  optimizer: adam
  lr: 0.0005
  gamma: 0.98
  target_update_period: 50
  greedy_probability: {start: 0.0, end: 0.95, increment_per_learn_call: 0.0005}

replay:
  plugin: replay_per
  capacity: 100000

training:
  episodes: 3000
  roaming_steps: 5000
  batch_size: 128
  learn_every: 1
  learn_calls_per_round: 500
  eval_episodes: 100
  keep_best: true
  test_episodes: 500
