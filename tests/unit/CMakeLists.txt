# Unit tests of core and libs/. Each plugin's unit tests live in plugins/<name>/test/.
qplan_test(test_motion SOURCES test_motion.cpp LIBS qplan::grid)
qplan_test(test_local_features SOURCES test_local_features.cpp LIBS qplan::grid)
qplan_test(test_params_config SOURCES test_params_config.cpp)
qplan_test(test_map_files SOURCES test_map_files.cpp LIBS qplan::maps)
qplan_test(test_data_files SOURCES test_data_files.cpp)
qplan_test(test_input_bounds SOURCES test_input_bounds.cpp LIBS qplan::maps)
target_include_directories(test_input_bounds PRIVATE ${PROJECT_SOURCE_DIR}/tests/plugin)
