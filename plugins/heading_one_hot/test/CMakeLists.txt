# heading_one_hot's tests: the augmenter linked directly, and `qplan train` /
# `qplan eval` with it named in environment.augmenters.
qplan_test(test_heading_one_hot SOURCES test_heading_one_hot.cpp
           LIBS qplan_heading_one_hot_impl qplan::grid)
qplan_test(test_heading_one_hot_cli SOURCES test_heading_one_hot_cli.cpp
           LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(test_heading_one_hot_cli PRIVATE
  QPLAN_HEADING_ONE_HOT_CONFIG="${PROJECT_SOURCE_DIR}/plugins/heading_one_hot/heading_one_hot.yaml")
add_dependencies(test_heading_one_hot_cli qplan qplan_heading_one_hot qplan_grid_env qplan_sector3
                 qplan_double_bp_q qplan_replay_per)
