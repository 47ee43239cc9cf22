find_package(GTest REQUIRED)
include(GoogleTest)

# qplan_test(<name> SOURCES ... LIBS ...): one GoogleTest binary, discovered
# into ctest. Unit tests link plugin implementations directly; loader,
# conformance and CLI tests go through dlopen and the qplan binary like users.
function(qplan_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE GTest::gtest_main qplan_core qplan_warnings ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE
    QPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    QPLAN_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data/real_maps"
    QPLAN_BUILD_PLUGIN_DIR="${QPLAN_BUILD_PLUGIN_DIR}"
    QPLAN_TEST_PLUGIN_DIR="${CMAKE_BINARY_DIR}/tests/test_plugins"
    QPLAN_BINARY="$<TARGET_FILE:qplan>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

add_subdirectory(unit)
add_subdirectory(plugin)
add_subdirectory(learning)
add_subdirectory(bridge)

# The report script (matplotlib, Debian's /usr/bin/python3): stdlib unittest.
find_program(QPLAN_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT QPLAN_SYSTEM_PYTHON)
  find_program(QPLAN_SYSTEM_PYTHON NAMES python3 REQUIRED)
endif()
add_test(NAME report.make_report
         COMMAND ${QPLAN_SYSTEM_PYTHON} -m unittest discover -s ${PROJECT_SOURCE_DIR}/tests/report)
set_tests_properties(report.make_report PROPERTIES TIMEOUT 300)

# The installed package (issue #9): install, move the prefix, build the two
# out-of-tree example plugins with find_package(qplan), train/evaluate/plan
# with them, and check no installed file names the source or build tree.
if(TARGET qplan_ompl_bridge)
  add_test(NAME install.out_of_tree
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/out_of_tree.sh
                   ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} "${CMAKE_BUILD_TYPE}"
                   "${CMAKE_CXX_FLAGS}")
  set_tests_properties(install.out_of_tree PROPERTIES TIMEOUT 300 LABELS install)
endif()
