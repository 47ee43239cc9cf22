# Tests of libs/maps (libqplan_maps): the map files of every format, tasks
# drawn on them, the parsers' fuzz findings and bounded inputs (configs too).
qplan_test(test_map_files SOURCES test_map_files.cpp LIBS qplan::maps)
qplan_test(test_drawn_tasks SOURCES test_drawn_tasks.cpp LIBS qplan::maps)
qplan_test(test_fuzz_regressions SOURCES test_fuzz_regressions.cpp LIBS qplan::maps)
qplan_test(test_input_bounds SOURCES test_input_bounds.cpp LIBS qplan::maps)
