# The bench of record (configs/bench/bench.yaml) split into 4 shards
# (docs/scale-out.md): `qplan merge` joins them into runs/sweeps/bench-4shards/
# merged/bench/bench/, the single-process run's files.
#   qplan sweep configs/sweeps/bench-4shards.yaml --list |
#     parallel -j 2 qplan sweep configs/sweeps/bench-4shards.yaml --job {}
#   qplan merge runs/sweeps/bench-4shards
name: bench-4shards
command: bench
configs:
  bench: ../bench/bench.yaml
shards: 4
