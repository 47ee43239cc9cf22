# qplan rooms stage (docs/beyond-the-paper.md §11), initialised from rooms_empty.yaml: 32x32
# maps of rooms with doors (grid_env's generator rooms).
base: rooms_empty.yaml

environment:
  generator: rooms
  rooms:
    room_size: [3, 7]
    door_width: [1, 2]
    extra_door_probability: 0.3

policy:
  greedy_probability: {start: 0.3, end: 0.95, increment_per_learn_call: 0.00005}

training:
  episodes: 1500
  count_roaming_episodes: false
  test_episodes: 500
