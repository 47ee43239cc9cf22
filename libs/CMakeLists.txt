# Libraries above the plugin ABI: the grid (types, motion model, shortest
# paths, grid episodes) and the map-file loaders on top of it.
add_subdirectory(grid)
add_subdirectory(maps)
