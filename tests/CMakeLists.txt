# qplan_test() comes from cmake/QplanTesting.cmake (included before plugins/,
# whose test/ folders use it too: each plugin's tests are in plugins/<name>/test/).
# Debian's /usr/bin/python3 (the report scripts' matplotlib), for every folder's tests.
find_program(QPLAN_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT QPLAN_SYSTEM_PYTHON)
  find_program(QPLAN_SYSTEM_PYTHON NAMES python3 REQUIRED)
endif()

# What the dlopen-based tests need built, though nothing links it: the CLI and
# every plugin (cmake/QplanPlugin.cmake collects them in QPLAN_PLUGIN_TARGETS).
get_property(qplan_plugin_targets GLOBAL PROPERTY QPLAN_PLUGIN_TARGETS)
set(QPLAN_RUNTIME_TARGETS qplan ${qplan_plugin_targets})

# qplan_sweep_test(<name>): a test of `qplan sweep` / `qplan merge` (<name>.cpp)
# that runs the qplan binary on the in-tree plugins and reads its outputs.
function(qplan_sweep_test name)
  qplan_test(${name} SOURCES ${name}.cpp LIBS qplan::runtime nlohmann_json::nlohmann_json)
  target_compile_definitions(${name} PRIVATE QPLAN_BINARY="$<TARGET_FILE:qplan>"
                             QPLAN_SYSTEM_PYTHON="${QPLAN_SYSTEM_PYTHON}")
  add_dependencies(${name} qplan qplan_grid_env qplan_sector3 qplan_ego_patch qplan_double_bp_q
                   qplan_double_q_tabular qplan_replay_per qplan_replay_uniform)
endfunction()

# The folders mirror the code (docs/architecture.md): each library's tests,
# the command's end-to-end tests (cli), the test plugins they load
# (fixtures/plugins), and the suites that are no one library's.
add_subdirectory(fixtures/plugins)
add_subdirectory(core)
add_subdirectory(grid)
add_subdirectory(maps)
add_subdirectory(crowd)
add_subdirectory(nn)
add_subdirectory(runtime)
add_subdirectory(bridge)
add_subdirectory(bench)
add_subdirectory(cli)
add_subdirectory(app)
add_subdirectory(learning)
add_subdirectory(interface_hash)

# The report script (matplotlib, Debian's /usr/bin/python3): stdlib unittest.
add_test(NAME report.make_report
         COMMAND ${QPLAN_SYSTEM_PYTHON} -m unittest discover -s ${PROJECT_SOURCE_DIR}/tests/report)
qplan_test_timeout(timeout 300)
set_tests_properties(report.make_report PROPERTIES TIMEOUT ${timeout})

# Sources cite docs sections, never issue numbers, and every cited section
# exists (docs/architecture.md, "Where things are explained"); the checker's own
# tests run it on scratch trees.
add_test(NAME docs.citations
         COMMAND ${QPLAN_SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/check_doc_citations.py
                 ${PROJECT_SOURCE_DIR})
add_test(NAME docs.citations_checker
         COMMAND ${QPLAN_SYSTEM_PYTHON} -m unittest discover -s ${PROJECT_SOURCE_DIR}/tests/docs)
set_tests_properties(docs.citations docs.citations_checker PROPERTIES TIMEOUT ${timeout})

# The docs' key tables are `qplan plugins --params` output (docs/plugins.md,
# "Every key of a plugin"); the bench planner types' tables need qplan bench.
if(TARGET qplan_bench)
  add_test(NAME docs.plugin_param_tables
           COMMAND ${QPLAN_SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/plugin_param_tables.py
                   --qplan $<TARGET_FILE:qplan> --check)
  set_tests_properties(docs.plugin_param_tables PROPERTIES TIMEOUT ${timeout})
endif()

# The installed package (issue #9): install, move the prefix, build the two
# out-of-tree example plugins with find_package(qplan), train/evaluate/plan
# with them, and check no installed file names the source or build tree.
if(TARGET qplan_ompl_bridge)
  add_test(NAME install.out_of_tree
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/out_of_tree.sh
                   ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} "${CMAKE_BUILD_TYPE}"
                   "${CMAKE_CXX_FLAGS}")
  set_tests_properties(install.out_of_tree PROPERTIES TIMEOUT ${timeout} LABELS install)
endif()

# One plugin, one folder (docs/plugins.md, "Writing a plugin"): a copy of the
# source tree with one plugin folder added, and nothing else edited, builds the
# plugin, lists it in `qplan plugins` and registers and passes its conformance
# ctests. Only the CLI, grid_env and the plugin are built (a few minutes the
# first time; the scratch build is kept, so a rerun builds only what changed).
set(scratch_cmake_args -G "${CMAKE_GENERATOR}" -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}
    -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER} "-DCMAKE_CXX_FLAGS=${CMAKE_CXX_FLAGS}"
    "-DCMAKE_EXE_LINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
    "-DCMAKE_SHARED_LINKER_FLAGS=${CMAKE_SHARED_LINKER_FLAGS}"
    "-DCMAKE_MODULE_LINKER_FLAGS=${CMAKE_MODULE_LINKER_FLAGS}"
    -DQPLAN_TEST_TIMEOUT_SCALE=${QPLAN_TEST_TIMEOUT_SCALE} -DQPLAN_WERROR=${QPLAN_WERROR})
if(CMAKE_CXX_COMPILER_LAUNCHER)
  list(APPEND scratch_cmake_args "-DCMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}")
endif()
add_test(NAME plugin_folder.scratch_plugin
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plugin_folder/scratch_plugin.sh
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/scratch_plugin ${scratch_cmake_args})
qplan_test_timeout(timeout 1800)
set_tests_properties(plugin_folder.scratch_plugin PROPERTIES TIMEOUT ${timeout} LABELS plugin_folder)
# The build information run.json records: a new commit recompiles one file.
add_test(NAME build_info.rebuild
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/build_info/rebuild.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(build_info.rebuild PROPERTIES TIMEOUT ${timeout} SKIP_RETURN_CODE 77)

# Sweep engines (issue #13): the same 4-job sweep run by GNU parallel, and as a
# Slurm array job on a private one-node cluster that the test starts and
# stops (tests/slurm/cluster.sh; it fails with the daemons' logs when they
# cannot start). Both compare the merged table with a single-process run.
qplan_test_timeout(timeout 300)
add_test(NAME sweep.gnu_parallel
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep/test_parallel_sweep.sh
                 ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(sweep.gnu_parallel PROPERTIES TIMEOUT ${timeout} LABELS sweep)
add_test(NAME slurm.sweep
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/test_slurm_sweep.sh
                 ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm.sweep PROPERTIES TIMEOUT ${timeout} LABELS slurm
                     ENVIRONMENT QPLAN_TEST_TIMEOUT_SCALE=${QPLAN_TEST_TIMEOUT_SCALE})

# The crowd baselines under `qplan eval` without weights, every dump replayed
# by scripts/verify_crowd_episodes.py (docs/crowd.md).
qplan_test_timeout(timeout 300)
add_test(NAME crowd.baselines_eval_and_verify
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/crowd/eval_and_verify.sh $<TARGET_FILE:qplan>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(crowd.baselines_eval_and_verify PROPERTIES TIMEOUT ${timeout} LABELS crowd)
