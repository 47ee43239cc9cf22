# The main job (scripts/main.sh): the transfer curriculum of both config sets
# -- configs/paper/ (faithful) and configs/qplan/ (recommended) -- each one
# `qplan curriculum` job with its own seed (1, the run of record's), run by
# GNU parallel side by side. The 3-seed study is curricula-3seeds.yaml.
name: main
command: curriculum
configs:
  paper: ../paper/curriculum.yaml
  qplan: ../qplan/curriculum.yaml
