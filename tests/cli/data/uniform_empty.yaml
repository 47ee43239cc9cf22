# configs/paper/empty.yaml with uniform replay instead of PER (a null removes
# an inherited key).
base: ../../../configs/paper/empty.yaml
replay:
  plugin: replay_uniform
  alpha: null
  beta_start: null
