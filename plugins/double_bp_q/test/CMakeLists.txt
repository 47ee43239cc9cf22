qplan_test(test_double_bp_q SOURCES test_double_bp_q.cpp LIBS qplan_double_bp_q_impl qplan_alloc_counter)
qplan_test(test_double_bp_q_precision SOURCES test_precision.cpp LIBS qplan_double_bp_q_impl
           qplan_alloc_counter)
