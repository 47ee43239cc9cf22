# point_world's tests: the environment linked directly, and the `qplan` binary on it.
qplan_test(test_point_world SOURCES test_point_world.cpp
           LIBS qplan_point_world_impl qplan_sector3_impl)
qplan_test(test_point_world_cli SOURCES test_point_world_cli.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(test_point_world_cli PRIVATE
  QPLAN_POINT_WORLD_CONFIG="${PROJECT_SOURCE_DIR}/plugins/point_world/point_world.yaml")
add_dependencies(test_point_world_cli qplan qplan_point_world qplan_sector3 qplan_double_bp_q
                 qplan_replay_uniform)
