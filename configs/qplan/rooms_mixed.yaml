# qplan mixed stage (docs/beyond-the-paper.md §11), initialised from the rooms stage: each
# task's map is rooms, a maze, a corridor network or 20% random obstacles,
# drawn per task (grid_env's generator mixed).
base: rooms.yaml

environment:
  generator: mixed
  mixed:
    kinds: [rooms, maze, corridors, dense]
  maze:
    corridor_width: [1, 3]
    loop_probability: 0.1
  corridors:
    corridor_width: [1, 3]
    corridor_count: [4, 10]
    corridor_length: [6, 24]

policy:
  greedy_probability: {start: 0.2, end: 0.95, increment_per_learn_call: 0.00005}

training:
  episodes: 1500
