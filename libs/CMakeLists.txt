# Libraries above the plugin ABI: the grid (types, motion model, shortest
# paths, grid episodes, the sector sampler), the map-file loaders on top of it,
# and the header-only replay storage of the replay-buffer plugins.
add_subdirectory(grid)
add_subdirectory(maps)
add_subdirectory(replay)
