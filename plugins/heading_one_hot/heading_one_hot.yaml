# configs/paper/empty.yaml with heading_one_hot's 8 features after the 5 of
# sector3 (a 13-input policy), and a budget that trains in a few seconds.
# Used by test/test_heading_one_hot_cli.cpp (README.md).
base: ../../configs/paper/empty.yaml

environment:
  augmenters:
    - plugin: heading_one_hot   # no parameters; `augmenters: [heading_one_hot]` is the same

training:
  episodes: 60
  start_step: 300
  batch_size: 32
  learn_step: 20
  eval_episodes: 10
  test_episodes: 50
