# qplan_test() comes from cmake/QplanTesting.cmake (included before plugins/,
# whose test/ folders use it too).
# Debian's /usr/bin/python3 (the report scripts' matplotlib), for every folder's tests.
find_program(QPLAN_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT QPLAN_SYSTEM_PYTHON)
  find_program(QPLAN_SYSTEM_PYTHON NAMES python3 REQUIRED)
endif()
add_subdirectory(unit)
add_subdirectory(plugin)
add_subdirectory(learning)
add_subdirectory(bridge)
add_subdirectory(interface_hash)
# Plugins that keep their tests in their own folder.
add_subdirectory(${PROJECT_SOURCE_DIR}/plugins/point_world/tests ${CMAKE_CURRENT_BINARY_DIR}/point_world)

# The report script (matplotlib, Debian's /usr/bin/python3): stdlib unittest.
add_test(NAME report.make_report
         COMMAND ${QPLAN_SYSTEM_PYTHON} -m unittest discover -s ${PROJECT_SOURCE_DIR}/tests/report)
qplan_test_timeout(timeout 300)
set_tests_properties(report.make_report PROPERTIES TIMEOUT ${timeout})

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
