# Tests of runtime/ (libqplan_runtime) and runtime/check (qplan_plugin_checks):
# statistics and task seeds, clip warnings, output names, plugin file hashes,
# the sweep file, `qplan sweep` and `qplan merge` of training runs, and the
# conformance checks on every plugin.
qplan_test(test_stats SOURCES test_stats.cpp LIBS qplan::runtime)
qplan_test(test_clip_watch SOURCES test_clip_watch.cpp LIBS qplan::runtime qplan_alloc_counter)
qplan_test(test_output_names SOURCES test_output_names.cpp LIBS qplan::runtime)
qplan_test(test_sha256 SOURCES test_sha256.cpp LIBS qplan::runtime)

# The sweep file, `qplan sweep` and `qplan merge` on train jobs (no OMPL needed).
foreach(name test_sweep test_sweep_bounds test_sweep_truth)
  qplan_sweep_test(${name})
endforeach()

# ---- conformance: the checks of qplan_plugin_checks on every plugin the build
# makes, with its default params and the CONFORMANCE_CASES of its
# qplan_add_plugin (in its own folder). Each case runs twice: as a
# `qplan check-plugin` ctest (check_plugin.<label>, the command a plugin
# author runs; added by qplan_add_plugin) and as GoogleTests of
# test_conformance, one per check.
get_property(conformance_labels GLOBAL PROPERTY QPLAN_CONFORMANCE_CASES)
set(conformance_cases_inc "")
foreach(label IN LISTS conformance_labels)
  get_property(plugin GLOBAL PROPERTY QPLAN_CONFORMANCE_PLUGIN_${label})
  get_property(overrides GLOBAL PROPERTY QPLAN_CONFORMANCE_OVERRIDES_${label})
  set(cpp_overrides "")
  foreach(assignment IN LISTS overrides)
    string(REPLACE "\\" "\\\\" assignment "${assignment}")
    string(REPLACE "\"" "\\\"" assignment "${assignment}")
    string(APPEND cpp_overrides "\"${assignment}\", ")
  endforeach()
  string(APPEND conformance_cases_inc "    {\"${label}\", \"${plugin}\", {${cpp_overrides}}},\n")
endforeach()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/conformance_cases.inc.new "${conformance_cases_inc}")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/conformance_cases.inc.new
               ${CMAKE_CURRENT_BINARY_DIR}/conformance_cases.inc COPYONLY)

qplan_test(test_conformance SOURCES test_conformance.cpp
           LIBS qplan_plugin_checks qplan_alloc_counter qplan::grid)
target_include_directories(test_conformance PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
add_dependencies(test_conformance ${qplan_plugin_targets})

# evaluate(), the resume rules and training, through the runtime library on
# point_world (a scripted corridor too, for evaluate()).
set(point_world_plugins qplan_point_world qplan_sector3 qplan_double_bp_q qplan_replay_uniform)
qplan_test(test_evaluation SOURCES test_evaluation.cpp LIBS qplan::runtime nlohmann_json::nlohmann_json)
add_dependencies(test_evaluation ${point_world_plugins})
qplan_test(test_resume_rules SOURCES test_resume_rules.cpp
           LIBS qplan::runtime nlohmann_json::nlohmann_json)
add_dependencies(test_resume_rules ${point_world_plugins})
qplan_test(test_training_point_world SOURCES test_training_point_world.cpp
           LIBS qplan::runtime nlohmann_json::nlohmann_json)
add_dependencies(test_training_point_world ${point_world_plugins})
