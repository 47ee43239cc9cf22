find_package(benchmark REQUIRED)
add_executable(qplan_perf bench_core.cpp)
target_link_libraries(qplan_perf PRIVATE benchmark::benchmark qplan_core qplan_double_bp_q_impl
                                         qplan_sector3_impl qplan_ego_patch_impl
                                         qplan_grid_env_impl qplan_replay_uniform_impl
                                         qplan_replay_per_impl qplan_warnings)

# libs/crowd's motion models: one crowd step under ORCA and social force.
add_executable(qplan_perf_crowd bench_crowd.cpp)
target_link_libraries(qplan_perf_crowd PRIVATE benchmark::benchmark qplan::crowd qplan_warnings)

# Evidence tool for docs/crowd.md: how ORCA humans fare in crossing scenarios.
add_executable(qplan_probe_orca_crowding probe_orca_crowding.cpp)
target_link_libraries(qplan_probe_orca_crowding PRIVATE qplan::crowd qplan_warnings)

# Evidence tool for docs/beyond-the-paper.md (not a benchmark: prints one line).
add_executable(qplan_probe_capacity probe_policy_capacity.cpp)
target_link_libraries(qplan_probe_capacity PRIVATE qplan_core qplan_double_bp_q_impl
                                                   qplan_sector3_impl qplan_grid_env_impl
                                                   qplan_warnings)

# Evidence tool: poses the paper's 5-value state cannot tell apart.
add_executable(qplan_probe_aliasing probe_state_aliasing.cpp)
target_link_libraries(qplan_probe_aliasing PRIVATE qplan_core qplan::runtime qplan_sector3_impl
                                                   qplan_ego_patch_impl qplan_grid_env_impl
                                                   qplan_warnings)

# The OMPL bridge's hot paths (docs/benchmarks.md).
if(TARGET qplan_ompl_bridge)
  add_executable(qplan_perf_bridge bench_bridge.cpp)
  target_link_libraries(qplan_perf_bridge PRIVATE benchmark::benchmark qplan_ompl_bridge
                                                  qplan_warnings)
  target_compile_definitions(qplan_perf_bridge PRIVATE QPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(qplan_perf_bridge qplan_ego_patch qplan_double_bp_q)
endif()

# One whole crowd_env step (humans, collisions, record, agent_states), and one
# greedy value_lookahead action.
add_executable(qplan_perf_crowd_env bench_crowd_env.cpp)
target_link_libraries(qplan_perf_crowd_env PRIVATE benchmark::benchmark qplan_crowd_env_impl
                                                   qplan_agent_states_impl
                                                   qplan_value_lookahead_impl qplan_warnings)
