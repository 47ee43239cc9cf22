# Libraries above the plugin ABI: the grid (types, motion model, shortest
# paths, grid episodes, the sector sampler), the map-file loaders on top of it,
# the header-only replay storage of the replay-buffer plugins, and the crowd
# world's geometry and motion models, and the learned policies' networks.
add_subdirectory(grid)
add_subdirectory(maps)
add_subdirectory(replay)
add_subdirectory(crowd)
if(NOT QPLAN_FUZZ)  # no parser in it: the fuzz preset leaves it out
  add_subdirectory(nn)
endif()
