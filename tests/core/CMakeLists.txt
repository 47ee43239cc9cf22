# Tests of core/ (libqplan_core): Params and YAML configs, the plugin loader
# and the interface hashes it checks, Rng, file I/O, data files, state and
# weights files, action choice, clipped readings.
qplan_test(test_action_choice SOURCES test_action_choice.cpp)
qplan_test(test_params_config SOURCES test_params_config.cpp)
qplan_test(test_params_inspect SOURCES test_params_inspect.cpp)
qplan_test(test_data_files SOURCES test_data_files.cpp)
qplan_test(test_state_file SOURCES test_state_file.cpp)
# Every writer's promises, the runtime's episode dump among them.
qplan_test(test_file_io SOURCES test_file_io.cpp LIBS qplan::runtime)
qplan_test(test_clipped_readings SOURCES test_clipped_readings.cpp LIBS qplan_alloc_counter)

# The loader against the real plugins and the test plugins (tests/fixtures/plugins).
find_package(Threads REQUIRED)
qplan_test(test_plugin_loader SOURCES test_plugin_loader.cpp LIBS ${CMAKE_DL_LIBS} Threads::Threads)
add_dependencies(test_plugin_loader qplan_test_plugins ${QPLAN_RUNTIME_TARGETS})
qplan_test(test_interface_hash SOURCES test_interface_hash.cpp)
add_dependencies(test_interface_hash qplan_test_plugins ${QPLAN_RUNTIME_TARGETS})
