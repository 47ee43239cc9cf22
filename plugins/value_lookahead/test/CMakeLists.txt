qplan_test(test_value_lookahead SOURCES test_value_lookahead.cpp
           LIBS qplan_value_lookahead_impl qplan_crowd_env_impl qplan_agent_states_impl)
