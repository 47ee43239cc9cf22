# configs/paper/empty.yaml with the curriculum's tabular Double Q
# (configs/paper/curriculum.yaml, algorithms.double_q_tabular): online, no
# replay, the stage's epsilon schedule kept. A null removes an inherited key.
base: ../../../configs/paper/empty.yaml
policy:
  plugin: double_q_tabular
  hidden: null
  activation: null
  optimizer: null
  replace_size: null
  lr: 0.1
  gamma: 0.95
  bins: [4, 4, 4, 8, 8]
replay: null
