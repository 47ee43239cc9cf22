# Unit tests of core. Each plugin's unit tests live in plugins/<name>/test/.
qplan_test(test_motion SOURCES test_motion.cpp)
qplan_test(test_local_features SOURCES test_local_features.cpp)
qplan_test(test_params_config SOURCES test_params_config.cpp)
qplan_test(test_map_files SOURCES test_map_files.cpp)
