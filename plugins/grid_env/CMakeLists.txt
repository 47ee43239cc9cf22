add_library(qplan_grid_env_impl STATIC grid_env.cpp task_generator.cpp structured_maps.cpp)
target_include_directories(qplan_grid_env_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(qplan_grid_env_impl PUBLIC qplan_core qplan::grid PRIVATE qplan_warnings)
# Conformance cases beyond the defaults; sensor.* configures the sensor the
# environment is checked with (default sector3).
qplan_add_plugin(NAME grid_env SOURCES register.cpp LIBS qplan_grid_env_impl
  CONFORMANCE_CASES
    ego_patch sensor.plugin=ego_patch
    forbid_masked corner_cutting=forbid "mask=[table1,motion_valid]" width=9 height=7
                  start_heading=random
    # Short episodes, so that truncation (not only termination) is exercised.
    truncating max_steps=6 mask=motion_valid
    sparse generator=sparse
    dense_table1 generator=dense mask=table1
    special_memory sensor.plugin=ego_patch generator=special min_start_goal_distance=10
                   "mask=[sensor_rule,dead_end]" memory_patch_radius=3
    # Turning in place (five actions) on structured maps, with the memory patch.
    spin_rooms actions=paper3_plus_spin generator=rooms corner_cutting=forbid mask=motion_valid
               width=24 height=24 memory_patch_radius=2
    spin_mixed actions=paper3_plus_spin generator=mixed sensor.plugin=ego_patch mask=sensor_rule
               width=21 height=21)

if(QPLAN_BUILD_TESTS)
  add_subdirectory(test)
endif()
