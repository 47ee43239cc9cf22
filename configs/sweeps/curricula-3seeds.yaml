# The transfer curricula of both config sets over three training seeds
# (docs/scale-out.md): 2 configs x 2 algorithms x 3 seeds = 12 `qplan curriculum`
# jobs. Seed 1 is the run of record's (docs/results/curriculum/); each seed
# draws its own training and test tasks (the test stream is disjoint from
# training). Run on one machine with GNU parallel (docs/scale-out.md):
#   qplan sweep configs/sweeps/curricula-3seeds.yaml --list |
#     parallel -j 2 qplan sweep configs/sweeps/curricula-3seeds.yaml --job {}
#   qplan merge runs/sweeps/curricula-3seeds
name: curricula-3seeds
command: curriculum
configs:
  paper: ../paper/curriculum.yaml
  qplan: ../qplan/curriculum.yaml
algorithms: [double_bp_q, double_q_tabular]
seeds: [1, 2, 3]
