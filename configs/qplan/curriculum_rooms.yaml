# A local policy for rooms and corridors (docs/beyond-the-paper.md §11): obstacle-free maps,
# rooms, then a mixed stage of rooms, mazes, corridors and random obstacles,
# with turning in place
# (environment.actions: paper3_plus_spin). Double BP Q only. Run:
#   qplan curriculum configs/qplan/curriculum_rooms.yaml --out DIR
# The run of record is docs/results/curriculum/rooms/; its bench entry is
# DoubleBPQ-qplan-rooms in configs/bench/bench.yaml.
name: rooms
seed: 11

stages:
  empty: {config: rooms_empty.yaml}
  rooms: {config: rooms.yaml, parent: empty}
  mixed: {config: rooms_mixed.yaml, parent: rooms}

algorithms:
  double_bp_q: {}
