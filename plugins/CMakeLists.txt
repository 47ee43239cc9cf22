# Each plugin: an ordinary static library with the implementation (linked by
# unit tests directly) plus a MODULE .so that only registers it.
add_subdirectory(sector3)
add_subdirectory(ego_patch)
add_subdirectory(grid_env)
add_subdirectory(point_world)
add_subdirectory(double_bp_q)
add_subdirectory(double_q_tabular)
add_subdirectory(replay_uniform)
add_subdirectory(replay_per)
