qplan_test(test_mlp SOURCES test_mlp.cpp LIBS qplan_double_bp_q_impl)
