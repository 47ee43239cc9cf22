# The paper-faithful Double BP Q curriculum over ten training seeds, a sweep
# (docs/scale-out.md): settles whether the 8-ary prioritised-replay tree changed
# the dense stage (docs/results/ablations.md, "The 8-ary PER sum tree over ten seeds").
#   qplan sweep configs/sweeps/paper-double-bp-q-10seeds.yaml --list |
#     parallel -j 2 qplan sweep configs/sweeps/paper-double-bp-q-10seeds.yaml --job {}
#   qplan merge runs/sweeps/paper-double-bp-q-10seeds
name: paper-double-bp-q-10seeds
command: curriculum
configs:
  paper: ../paper/curriculum.yaml
algorithms: [double_bp_q]
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
