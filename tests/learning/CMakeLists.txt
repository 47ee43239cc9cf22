qplan_test(test_learning SOURCES test_learning.cpp LIBS qplan::runtime nlohmann_json::nlohmann_json
           ZLIB::ZLIB)
add_dependencies(test_learning qplan_sector3 qplan_ego_patch qplan_grid_env qplan_double_bp_q
                 qplan_double_q_tabular
                 qplan_replay_uniform qplan_replay_per
                 qplan_crowd_env qplan_agent_states qplan_value_lookahead)
